// Every return region, sampled: for several materials (associated and not, Tresca, nearly
// incompressible, the dilatancy limit, softening) trial stresses are built backwards inside each
// region (returned stress X strictly inside the facet, flows with multipliers >= 0.2 of a stress
// scale; mohr_coulomb_support.hpp), placed on tensors with yy at a random principal position and a
// random in-plane angle, and reached from an admissible state. The update must find the region,
// X, and with softening the plastic strain the sample was built for.
#include "material/material.hpp"
#include "unit/material/mohr_coulomb_support.hpp"

#include <gtest/gtest.h>

#include <random>

namespace runout {
namespace {

using test::degrees;

void check_regions(const test::MaterialParameters& parameters, double stress_scale, unsigned seed) {
  const MohrCoulomb model = parameters.model();
  ASSERT_NO_THROW(validate(model));
  const test::Hooke hooke = parameters.hooke();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> angle(0.0, test::pi);
  std::uniform_int_distribution<int> position(0, 2);
  const bool softens = parameters.softening_plastic_strain > 0.0;
  std::uniform_real_distribution<double> eps_new_distribution(0.3 * parameters.softening_plastic_strain,
                                                              0.9 * parameters.softening_plastic_strain);
  const Sym3 sigma_n{-0.5 * stress_scale, -stress_scale, 0.1 * stress_scale, -0.6 * stress_scale};
  int n_failures = 0;
  for (ReturnRegion region : test::plastic_regions) {
    for (int sample = 0; sample < 300 && n_failures < 5; ++sample) {
      const double eps_new = softens ? eps_new_distribution(rng) : 0.0;
      const test::RegionSample s = test::sample_region(region, hooke, parameters.at(eps_new), stress_scale, rng);
      const double eps_n = softens ? eps_new - s.plastic_strain_increment : 0.0;
      ASSERT_GE(eps_n, 0.0);
      const int yy_position = position(rng);
      const double theta = angle(rng);
      const Sym3 trial = test::tensor_from_principal(s.trial, yy_position, theta);
      const Sym3 expected = test::tensor_from_principal(s.returned, yy_position, theta);
      const UpdateWithTangent result = update_with_tangent(model, {sigma_n, eps_n}, hooke.compliance(trial - sigma_n));
      // Rounding of the construction through C^-1 and back: 1e-10 of the largest stress.
      const double tolerance = 1e-10 * (s.trial.cwiseAbs().maxCoeff() + stress_scale);
      const Sym3 error = result.state.sigma - expected;
      const bool ok = result.region == region &&
                      std::max({std::abs(error.xx), std::abs(error.zz), std::abs(error.xz), std::abs(error.yy)}) <= tolerance &&
                      (!softens || std::abs(result.state.eps_p - eps_new) <= 1e-9 * eps_new);
      if (!ok) {
        ++n_failures;
        ADD_FAILURE() << to_string(region) << " sample " << sample << ": got " << to_string(result.region)
                      << ", stress error " << error.xx << " " << error.zz << " " << error.xz << " " << error.yy
                      << ", eps_p " << result.state.eps_p << " for " << eps_new;
      }
    }
  }
}

// E, nu, c, phi, psi, c_r, phi_r, psi_r, eps_ref, t
TEST(ReturnRegions, ZeroDilatancy) {
  check_regions({50e6, 0.25, 10e3, degrees(30.0), 0.0, 10e3, degrees(30.0), 0.0, 0.0, 2e3}, 20e3, 1);
}

TEST(ReturnRegions, Associated) {
  // psi = phi = 12 deg is within (1 + 2 nu) sin(psi) < 1 - 2 nu at nu = 0.2 (0.29 < 0.6).
  check_regions({50e6, 0.2, 10e3, degrees(12.0), degrees(12.0), 10e3, degrees(12.0), degrees(12.0), 0.0, 5e3}, 20e3, 2);
}

TEST(ReturnRegions, DilatancyNearItsLimit) {
  // nu = 0.3: the limit is sin(psi) < 0.25, psi < 14.48 deg.
  check_regions({50e6, 0.3, 10e3, degrees(40.0), degrees(14.4), 10e3, degrees(40.0), degrees(14.4), 0.0, 3e3}, 20e3, 3);
}

TEST(ReturnRegions, Tresca) {
  // phi = 0: no apex, t as given.
  check_regions({50e6, 0.3, 30e3, 0.0, 0.0, 30e3, 0.0, 0.0, 0.0, 10e3}, 40e3, 4);
}

TEST(ReturnRegions, NearlyIncompressible) {
  check_regions({50e6, 0.49, 10e3, degrees(35.0), 0.0, 10e3, degrees(35.0), 0.0, 0.0, 1e3}, 20e3, 5);
}

TEST(ReturnRegions, Softening) {
  check_regions({50e6, 0.25, 20e3, degrees(38.0), degrees(8.0), 5e3, degrees(30.0), 0.0, 0.05, 2e3}, 20e3, 6);
}

TEST(ReturnRegions, StiffRockSmallStrength) {
  // 10 GPa and 50 kPa: plastic multipliers near 1e-6, the stresses far below E.
  check_regions({10e9, 0.25, 50e3, degrees(40.0), degrees(5.0), 50e3, degrees(40.0), degrees(5.0), 0.0, 20e3}, 100e3, 7);
}

}  // namespace
}  // namespace runout
