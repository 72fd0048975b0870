// Random strain histories through the Mohr-Coulomb update: 10^5 increments per material, sizes
// from 1e-8 to 1e-1 (elastic creep to violent separation), fixed seed. After every step the
// result must be finite, admissible, coaxial with the trial and in the same principal order, and
// satisfy the Kuhn-Tucker conditions of the return (the plastic part of the trial lies in the
// cone of the flows of the surfaces active at the result), with the plastic strain accumulated as
// docs/theory.md defines it.
#include "material/material.hpp"
#include "unit/material/mohr_coulomb_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <vector>

namespace runout {
namespace {

using test::degrees;

// Runs n_steps increments and checks each; `reachable` are the plastic regions the material has
// (with the cut-off at the apex the cut-off's faces and corners collapse onto it).
void run_history(const test::MaterialParameters& parameters, unsigned seed, int n_steps,
                 const std::vector<ReturnRegion>& reachable) {
  const MohrCoulomb model = parameters.model();
  const test::Hooke hooke = parameters.hooke();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit_interval(-1.0, 1.0);
  std::uniform_real_distribution<double> decade(-8.0, -1.0);
  std::uniform_real_distribution<double> chance(0.0, 1.0);
  const MaterialState k0{{-30e3, -60e3, 0.0, -30e3}, 0.0};
  MaterialState state = k0;
  std::map<ReturnRegion, int> regions;
  int n_failures = 0;
  for (int step = 0; step < n_steps && n_failures < 10; ++step) {
    if (step % 2000 == 0) state = k0;  // a fresh buried state now and then, so softening recurs
    const double size = std::pow(10.0, decade(rng));
    // Plane strain (yy = 0) mostly; an out-of-plane component now and then exercises the API.
    const Sym3 d_eps{size * unit_interval(rng), size * unit_interval(rng), size * unit_interval(rng),
                     chance(rng) < 0.1 ? size * unit_interval(rng) : 0.0};
    const Sym3 trial = state.sigma + hooke.stiffness(d_eps);
    const UpdateWithTangent result = update_with_tangent(model, state, d_eps);
    const MaterialState& next = result.state;
    ++regions[result.region];
    const test::Strength strength = parameters.at(next.eps_p);
    const double mean = next.sigma.trace() / 3.0;
    // The brief's scale: c cos(phi) + |p|, at the new strength.
    const double scale = strength.cohesion * std::cos(strength.friction_angle) + std::abs(mean);
    std::string failed;
    const auto require = [&](bool condition, const char* what) {
      if (!condition) failed += std::string(" ") + what;
    };
    require(std::isfinite(next.sigma.xx) && std::isfinite(next.sigma.zz) && std::isfinite(next.sigma.xz) &&
              std::isfinite(next.sigma.yy) && std::isfinite(next.eps_p) && result.tangent.allFinite(),
            "finite");
    // Admissible by the test's own strength (parameters.at) and eigenvalues, not the code's
    // yield_function: the cone f_13 <= 0 ...
    const test::Eigen3 returned = test::eigen_decomposition(next.sigma);
    require(strength.f(returned.values, 0, 2) <= 1e-10 * scale, "admissible");
    // ... and sigma_1 <= t; the slack is the rounding of recomputing eigenvalues from the tensor.
    require(returned.values[0] <= strength.tension + 1e-12 * (scale + std::abs(strength.tension)), "cut-off");
    require(next.eps_p >= state.eps_p, "eps_p grows");
    // Coaxial and in the trial's principal order: V^T sigma V diagonal, its diagonal descending.
    const test::Eigen3 trial_axes = test::eigen_decomposition(trial);
    const Eigen::Matrix3d in_trial_axes = trial_axes.vectors.transpose() * test::full_matrix(next.sigma) * trial_axes.vectors;
    const double trial_size = trial_axes.values.cwiseAbs().maxCoeff() + scale;
    const double rounding = 1e-10 * trial_size;
    const Eigen::Vector3d x = in_trial_axes.diagonal();
    require((in_trial_axes - Eigen::Matrix3d(x.asDiagonal())).cwiseAbs().maxCoeff() <= rounding, "coaxial");
    require(x[0] >= x[1] - rounding && x[1] >= x[2] - rounding, "order");
    // Kuhn-Tucker conditions and the plastic strain measure.
    require(test::in_flow_cone(x, trial_axes.values, strength, hooke, 1e-8 * trial_size), "Kuhn-Tucker");
    const Eigen::Vector3d plastic_strain = hooke.compliance(Eigen::Vector3d(trial_axes.values - x));
    const Eigen::Vector3d deviator = plastic_strain - plastic_strain.mean() * Eigen::Vector3d::Ones();
    const double expected_increment = std::sqrt(2.0 * deviator.squaredNorm());
    // Slack: the Newton tolerance of the softening iteration, the rounding of the trial (relative to
    // G), and that of eps_p itself, which grows large where the cut-off keeps opening the material.
    require(std::abs(next.eps_p - state.eps_p - expected_increment) <=
                1e-8 * expected_increment + 1e-9 * trial_size / hooke.shear() + 1e-15 * next.eps_p,
            "plastic strain");
    if (!failed.empty()) {
      ++n_failures;
      ADD_FAILURE() << "step " << step << " failed:" << failed << ", region " << to_string(result.region) << "\n sigma_n (" << state.sigma.xx
                    << ", " << state.sigma.zz << ", " << state.sigma.xz << ", " << state.sigma.yy << ") eps_p "
                    << state.eps_p << "\n d_eps (" << d_eps.xx << ", " << d_eps.zz << ", " << d_eps.xz << ", " << d_eps.yy
                    << ")\n result (" << next.sigma.xx << ", " << next.sigma.zz << ", " << next.sigma.xz << ", "
                    << next.sigma.yy << ") eps_p " << next.eps_p << " f " << yield_function(model, next);
    }
    state = next;
  }
  std::string histogram;
  for (const auto& [region, count] : regions) histogram += std::string(to_string(region)) + "=" + std::to_string(count) + " ";
  ::testing::Test::RecordProperty("regions", histogram);
  // The history must have visited every region, or it proves less than it claims.
  for (ReturnRegion region : reachable) EXPECT_GT(regions[region], 0) << to_string(region);
  EXPECT_GT(regions[ReturnRegion::elastic], 0);
}

const std::vector<ReturnRegion> all_regions(std::begin(test::plastic_regions), std::end(test::plastic_regions));

TEST(RandomStrain, SeparatingGranularMaterial) {
  // C2009's granular material: c = 1 Pa ("to avoid numerical problems"), phi = 30 deg, psi = 0,
  // no tension (t = 0: separated points carry no stress).
  run_history({50e6, 0.25, 1.0, degrees(30.0), 0.0, 1.0, degrees(30.0), 0.0, 0.0, 0.0}, 1, 100000, all_regions);
}

TEST(RandomStrain, CohesiveDilatantSoftening) {
  // c 20 -> 2 kPa, phi 38 -> 30 deg, psi 8 -> 0 deg over eps_p = 0.01, t = 1 kPa (below the
  // residual apex 3.5 kPa, so the corners stay).
  run_history({50e6, 0.25, 20e3, degrees(38.0), degrees(8.0), 2e3, degrees(30.0), 0.0, 0.01, 1e3}, 2, 100000,
              all_regions);
}

TEST(RandomStrain, CutOffAtTheApex) {
  // t above c cot(phi): the cut-off sits at the apex, every corner collapses onto it.
  run_history({50e6, 0.3, 10e3, degrees(25.0), degrees(5.0), 10e3, degrees(25.0), degrees(5.0), 0.0, 1e9}, 3, 100000,
              {ReturnRegion::main_plane, ReturnRegion::edge_triaxial_compression, ReturnRegion::edge_triaxial_extension,
               ReturnRegion::apex});
}

}  // namespace
}  // namespace runout
