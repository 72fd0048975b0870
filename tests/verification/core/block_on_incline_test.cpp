// A block on a frictional base under tilted gravity (the base stays on a grid line; gravity turns
// by theta). Held by a no-slip base while its weight settles (so its stress is the settled one
// and nothing vibrates at release), then given the base friction phi_b at t = 0. Rigid-block
// mechanics: while sliding, the centre of mass moves by 0.5 g (sin th - tan phi_b cos th) t^2;
// when tan phi_b >= tan th, it does not move at all. Both hold wherever on the nodes near the base
// the friction acts (base.friction_nodes): the block's total tangential impulse is the same.
#include <gtest/gtest.h>

#include <cmath>

#include "core/simulation.hpp"
#include "verification/core/lab_scene.hpp"

namespace runout {
namespace {

constexpr double g = 9.81;
constexpr double h = 0.0125;
constexpr double block_x0 = 0.05;
constexpr double block_width = 8 * h;
constexpr double block_height = 4 * h;

// The block settled on a no-slip base, given the friction angle phi_b from t = 0 on, on the base's
// line of nodes or on every node its normal reaction reaches.
core::Simulation released_block(double theta_deg, double phi_b_deg, bool friction_follows_reaction) {
  const double theta = theta_deg * M_PI / 180.0;
  auto scene = testing::block_scene(testing::elastic_material(2000.0, 5.0e6, 0.25), h, 48, 8, block_x0, block_width,
                                    block_height);
  scene.walls = {testing::mirror_wall("back", 0, 0.0, +1), testing::mirror_wall("end", 0, 48 * h, -1),
                 testing::contact_wall("base", 1, 0.0, +1, std::numeric_limits<double>::infinity())};
  scene.gravity = g * Vec2(std::sin(theta), -std::cos(theta));
  scene.config.initial.relaxation_max_steps = 4000;
  scene.config.initial.relaxation_tolerance = 1e-4;
  core::Simulation simulation(scene);
  simulation.form_initial_state();
  simulation.wall("base").friction_coefficient = std::tan(phi_b_deg * M_PI / 180.0);
  simulation.wall("base").friction_follows_reaction = friction_follows_reaction;
  return simulation;
}

double centre_of_mass_x(const core::Points& points) {
  double moment = 0.0, mass = 0.0;
  for (std::size_t p = 0; p < points.size(); ++p) {
    moment += points.mass[p] * points.x[p].x();
    mass += points.mass[p];
  }
  return moment / mass;
}

class BlockOnIncline : public ::testing::TestWithParam<bool> {};

TEST_P(BlockOnIncline, SlidesWithCoulombAcceleration) {
  const double theta = 30.0, phi_b = 20.0;
  core::Simulation simulation = released_block(theta, phi_b, GetParam());
  const double x_start = centre_of_mass_x(simulation.points());
  const double end = 0.5;
  while (simulation.time() < end) simulation.step();
  const double t = simulation.time();
  const double th = theta * M_PI / 180.0, phi = phi_b * M_PI / 180.0;
  const double expected = 0.5 * g * t * t * (std::sin(th) - std::tan(phi) * std::cos(th));  // 0.227 m
  const double moved = centre_of_mass_x(simulation.points()) - x_start;
  // 1 %: the bound. The block's elastic vibration after release changes the mean normal
  // force by far less (its period, ~4 ms, is short against 0.5 s).
  EXPECT_NEAR(moved, expected, 0.01 * expected);
}

TEST_P(BlockOnIncline, StaysPutWhenFrictionHolds) {
  core::Simulation simulation = released_block(30.0, 35.0, GetParam());
  while (simulation.time() < 1.0) simulation.step();
  const auto& points = simulation.points();
  double largest = 0.0;
  for (std::size_t p = 0; p < points.size(); ++p) largest = std::max(largest, (points.x[p] - points.x_start[p]).norm());
  // The bound: no point moves by 0.01 h (the block's elastic strains, rho g H / E ~ 2e-4,
  // move points by ~1e-5 m at most, and they have formed before t = 0).
  EXPECT_LT(largest, 0.01 * h);
}

INSTANTIATE_TEST_SUITE_P(FrictionNodes, BlockOnIncline, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "NormalReaction" : "WallLine"; });

}  // namespace
}  // namespace runout
