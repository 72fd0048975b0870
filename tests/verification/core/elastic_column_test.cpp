// An elastic column under its own weight, laterally confined by free-slip walls on a frictionless
// base, settled by damped relaxation from zero stress. Exact: uniaxial strain, and the vertical
// stress at a point is the weight of the material above it, sigma_zz = -rho g (H - Z) with Z the
// point's initial height (mass above a point is conserved, so this holds at finite strain too).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/simulation.hpp"
#include "verification/core/lab_scene.hpp"

namespace runout {
namespace {

constexpr double density = 2000.0;
constexpr double gravity = 9.81;
constexpr double height = 1.0;

double settled_stress_error(int cells_over_height) {
  const double h = height / cells_over_height;
  const double width = 2.0 * h;
  // E large enough that the column shortens by rho g H / M ~ 1e-4 of its height.
  auto scene = testing::block_scene(testing::elastic_material(density, 2.0e8, 0.25), h, 2, cells_over_height + 2, 0.0,
                                    width, height);
  scene.walls = {testing::mirror_wall("left", 0, 0.0, +1), testing::mirror_wall("right", 0, width, -1),
                 testing::contact_wall("base", 1, 0.0, +1, 0.0)};
  scene.config.initial.relaxation_tolerance = 1e-7;
  scene.config.initial.relaxation_max_steps = 400 * cells_over_height;
  core::Simulation simulation(scene);
  std::vector<double> initial_height;
  for (const auto& x : simulation.points().x) initial_height.push_back(x.y());
  simulation.form_initial_state();
  double max_error = 0.0;
  const auto& points = simulation.points();
  for (std::size_t p = 0; p < points.size(); ++p) {
    const double exact = -density * gravity * (height - initial_height[p]);
    max_error = std::max(max_error, std::abs(points.sigma[p].zz - exact));
  }
  return max_error / (density * gravity * height);
}

TEST(ElasticColumn, SelfWeightStressConvergesAtLeastLinearly) {
  const std::vector<int> resolutions = {4, 8, 16, 32, 64};
  std::vector<double> errors;
  for (int n : resolutions) {
    errors.push_back(settled_stress_error(n));
    RecordProperty("error_h_over_" + std::to_string(n), std::to_string(errors.back()));
  }
  for (std::size_t k = 0; k + 1 < errors.size(); ++k) {
    // At least linear convergence: halving h at least halves the error (10 % slack for the
    // relaxation tolerance, which is 1e-7 of the weight and so far below these errors).
    EXPECT_LT(errors[k + 1], 0.55 * errors[k]) << "h = H/" << resolutions[k + 1];
  }
  // The bound at the finest size.
  EXPECT_LT(errors.back(), 0.02);
}

}  // namespace
}  // namespace runout
