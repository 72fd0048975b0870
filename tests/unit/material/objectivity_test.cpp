// Isotropy of the stress updates: turning the state and the strain increment by a rotation in the
// (x, z) plane turns the result by it, update(R sigma R^T, R d_eps R^T) = R update(sigma, d_eps) R^T,
// in every regime (elastic, Mohr-Coulomb, cut-off, softening).
#include "material/material.hpp"
#include "unit/material/mohr_coulomb_support.hpp"

#include <gtest/gtest.h>

#include <random>

namespace runout {
namespace {

using test::degrees;
using test::rotate_in_plane;

void expect_objective(const ConstitutiveModel& model, const MaterialState& state, const Sym3& d_eps, double angle,
                      double stress_scale) {
  const MaterialState turned_first =
      update(model, {rotate_in_plane(state.sigma, angle), state.eps_p}, rotate_in_plane(d_eps, angle));
  const MaterialState updated = update(model, state, d_eps);
  const Sym3 turned_after = rotate_in_plane(updated.sigma, angle);
  // Rounding of the rotations and the principal decomposition: 1e-11 of the stresses involved.
  const double tolerance = 1e-11 * stress_scale;
  EXPECT_NEAR(turned_first.sigma.xx, turned_after.xx, tolerance);
  EXPECT_NEAR(turned_first.sigma.zz, turned_after.zz, tolerance);
  EXPECT_NEAR(turned_first.sigma.xz, turned_after.xz, tolerance);
  EXPECT_NEAR(turned_first.sigma.yy, turned_after.yy, tolerance);
  EXPECT_NEAR(turned_first.eps_p, updated.eps_p, 1e-11 * (updated.eps_p + 1e-6));
}

TEST(Objectivity, RandomRotationsOfRandomIncrements) {
  const ConstitutiveModel models[] = {
      LinearElastic{40e6, 0.3},
      make_mohr_coulomb(40e6, 0.3, 10e3, degrees(32.0), 0.0, 2e3),
      make_mohr_coulomb(40e6, 0.3, 10e3, degrees(32.0), degrees(6.0), 1e9),
      with_softening(make_mohr_coulomb(40e6, 0.3, 10e3, degrees(32.0), degrees(4.0), 2e3), 1e3, degrees(26.0), 0.0,
                     0.02)};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit_interval(-1.0, 1.0);
  std::uniform_real_distribution<double> angle(-test::pi, test::pi);
  std::uniform_real_distribution<double> decade(-6.0, -2.0);
  int n_cases = 0;
  for (const ConstitutiveModel& model : models) {
    for (int sample = 0; sample < 400; ++sample) {
      // An admissible start: a compressive state from the K0 range, then a random increment.
      const double vertical = -100e3 * (0.1 + 0.9 * (unit_interval(rng) + 1.0) / 2.0);
      const MaterialState state{{0.6 * vertical, vertical, 0.05 * vertical * unit_interval(rng), 0.6 * vertical},
                                0.01 * (unit_interval(rng) + 1.0)};
      const double size = std::pow(10.0, decade(rng));
      const Sym3 d_eps{size * unit_interval(rng), size * unit_interval(rng), size * unit_interval(rng), 0.0};
      const double stress_scale = 100e3 + 40e6 * size;
      expect_objective(model, state, d_eps, angle(rng), stress_scale);
      ++n_cases;
    }
  }
  EXPECT_EQ(n_cases, 1600);
}

}  // namespace
}  // namespace runout
