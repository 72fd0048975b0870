// The consistent tangent of update_with_tangent against central finite differences of update(),
// in the interior of every return region, with and without softening.
#include "material/material.hpp"
#include "unit/material/mohr_coulomb_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>

namespace runout {
namespace {

using test::degrees;

// Central differences of update() with respect to each component of d_eps (xx, zz, xz, yy; tensor
// shear). step: strain. Truncation error O(step^2) (the map is smooth inside a region), rounding
// about 1e-16 |sigma| / step.
Eigen::Matrix4d finite_difference_tangent(const MohrCoulomb& model, const MaterialState& state, const Sym3& d_eps,
                                          double step) {
  Eigen::Matrix4d tangent;
  for (int j = 0; j < 4; ++j) {
    Sym3 plus = d_eps;
    Sym3 minus = d_eps;
    double* plus_component[] = {&plus.xx, &plus.zz, &plus.xz, &plus.yy};
    double* minus_component[] = {&minus.xx, &minus.zz, &minus.xz, &minus.yy};
    *plus_component[j] += step;
    *minus_component[j] -= step;
    const Sym3 difference = update(model, state, plus).sigma - update(model, state, minus).sigma;
    tangent.col(j) = Eigen::Vector4d(difference.xx, difference.zz, difference.xz, difference.yy) / (2.0 * step);
  }
  return tangent;
}

// E = 30 MPa, nu = 0.25, c = 15 kPa, phi = 35 deg, psi = 8 deg, t = 4 kPa; with softening to
// c = 3 kPa, phi = 28 deg, psi = 2 deg at eps_p = 0.05.
const test::MaterialParameters perfect{30e6, 0.25, 15e3, degrees(35.0), degrees(8.0), 15e3, degrees(35.0),
                                       degrees(8.0), 0.0, 4e3};
const test::MaterialParameters softening{30e6, 0.25, 15e3, degrees(35.0), degrees(8.0), 3e3, degrees(28.0),
                                         degrees(2.0), 0.05, 4e3};

// Samples every region, places the trial on a tensor (random yy position and in-plane angle),
// reaches it from a fixed admissible state, and compares tangents. Relative to the largest entry
// of the two: 1e-6 (the brief's bound; the differences themselves are good to about 1e-8 here).
void check_tangents(const test::MaterialParameters& parameters, double eps_new_lo, double eps_new_hi) {
  const MohrCoulomb model = parameters.model();
  const test::Hooke hooke = parameters.hooke();
  std::mt19937 rng(20240917);
  std::uniform_real_distribution<double> eps_new_distribution(eps_new_lo, eps_new_hi);
  std::uniform_real_distribution<double> angle(0.0, test::pi);
  std::uniform_int_distribution<int> position(0, 2);
  const Sym3 sigma_n{-20e3, -40e3, 3e3, -25e3};
  double worst = 0.0;
  for (ReturnRegion region : test::plastic_regions) {
    for (int sample = 0; sample < 20; ++sample) {
      const double eps_new = eps_new_distribution(rng);
      const test::RegionSample s = test::sample_region(region, hooke, parameters.at(eps_new), 20e3, rng);
      const double eps_n = parameters.softening_plastic_strain > 0.0 ? eps_new - s.plastic_strain_increment : 0.0;
      ASSERT_GE(eps_n, 0.0);
      const Sym3 trial = test::tensor_from_principal(s.trial, position(rng), angle(rng));
      const Sym3 d_eps = hooke.compliance(trial - sigma_n);
      const MaterialState state{sigma_n, eps_n};
      const UpdateWithTangent result = update_with_tangent(model, state, d_eps);
      SCOPED_TRACE(std::string(to_string(region)) + " sample " + std::to_string(sample));
      ASSERT_EQ(result.region, region);
      // The sample's own return and plastic strain (1e-9: rounding of the construction).
      const Sym3 expected = test::tensor_from_principal(s.returned, 0, 0.0);
      EXPECT_NEAR(result.state.sigma.trace(), expected.trace(), 1e-9 * 100e3);
      if (parameters.softening_plastic_strain > 0.0) {
        EXPECT_NEAR(result.state.eps_p, eps_new, 1e-9 * eps_new);
      }
      const Eigen::Matrix4d numerical = finite_difference_tangent(model, state, d_eps, 1e-8);
      const double size = std::max(result.tangent.cwiseAbs().maxCoeff(), numerical.cwiseAbs().maxCoeff());
      worst = std::max(worst, (result.tangent - numerical).cwiseAbs().maxCoeff() / size);
      EXPECT_LE((result.tangent - numerical).cwiseAbs().maxCoeff(), 1e-6 * size)
          << "analytic\n" << result.tangent << "\nnumerical\n" << numerical;
    }
  }
  std::ostringstream worst_text;
  worst_text << std::scientific << worst;
  ::testing::Test::RecordProperty("worst_relative_difference", worst_text.str());
}

TEST(MohrCoulombTangent, MatchesFiniteDifferencesInEveryRegion) { check_tangents(perfect, 0.0, 0.0); }

TEST(MohrCoulombTangent, MatchesFiniteDifferencesWhileSoftening) {
  // eps_new inside the softening range: the strength moves with the strain increment.
  check_tangents(softening, 0.015, 0.045);
}

TEST(MohrCoulombTangent, MatchesFiniteDifferencesPastTheReferenceStrain) {
  // eps_n < eps_ref <= eps_new would need a sample straddling it; eps_new beyond, from eps_n beyond.
  check_tangents(softening, 0.08, 0.1);
}

TEST(MohrCoulombTangent, ElasticTangentIsHooke) {
  const MohrCoulomb model = perfect.model();
  const UpdateWithTangent result = update_with_tangent(model, {Sym3{-20e3, -40e3, 0.0, -25e3}, 0.0}, Sym3{1e-5, 0, 0, 0});
  ASSERT_EQ(result.region, ReturnRegion::elastic);
  const test::Hooke hooke = perfect.hooke();
  // Column xx of Hooke's law in plane strain: (lambda + 2G, lambda, 0, lambda); shear 2G on tensor shear.
  EXPECT_NEAR(result.tangent(0, 0), hooke.lambda() + 2.0 * hooke.shear(), 1e-6);
  EXPECT_NEAR(result.tangent(1, 0), hooke.lambda(), 1e-6);
  EXPECT_NEAR(result.tangent(3, 0), hooke.lambda(), 1e-6);
  EXPECT_NEAR(result.tangent(2, 2), 2.0 * hooke.shear(), 1e-6);
  EXPECT_NEAR(result.tangent(2, 0), 0.0, 1e-6);
}

}  // namespace
}  // namespace runout
