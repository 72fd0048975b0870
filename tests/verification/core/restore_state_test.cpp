// Restoring a saved state continues the run exactly: an explicit step is a function of the state
// alone (points, clock, walls), so a run that saves at step 40 and resumes in a fresh Simulation
// must reproduce the uninterrupted run bit for bit (same build, same thread count). The reference
// is the uninterrupted run itself, an independent execution path (no restore).
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>

#include "core/simulation.hpp"
#include "verification/core/lab_scene.hpp"

namespace runout {
namespace {

domain::Scene collapsing_block() {
  // A 0.2 m x 0.4 m Mohr-Coulomb block on a frictional base, free to collapse on its right side.
  auto scene = testing::block_scene(testing::mohr_coulomb_material(1600.0, 1.0e6, 0.3, 0.0, 30.0), 0.05, 16, 10,
                                    0.0, 0.2, 0.4);
  scene.walls = {testing::mirror_wall("back", 0, 0.0, +1), testing::contact_wall("base", 1, 0.0, +1, 0.4)};
  return scene;
}

TEST(RestoreState, ResumedRunEqualsUninterruptedRunBitwise) {
  const domain::Scene scene = collapsing_block();
  core::Simulation uninterrupted(scene);
  uninterrupted.form_initial_state();
  core::Simulation first_half(scene);
  first_half.form_initial_state();
  for (int k = 0; k < 40; ++k) {
    uninterrupted.step();
    first_half.step();
  }
  const core::SimulationState saved = first_half.state();
  core::Simulation resumed(scene);  // seeded afresh, never relaxed
  resumed.restore(saved);
  for (int k = 0; k < 60; ++k) {
    uninterrupted.step();
    resumed.step();
  }
  ASSERT_EQ(resumed.n_steps(), uninterrupted.n_steps());
  EXPECT_EQ(resumed.time(), uninterrupted.time());
  const auto& a = uninterrupted.points();
  const auto& b = resumed.points();
  ASSERT_EQ(a.size(), b.size());
  double largest_speed = 0.0;
  for (std::size_t p = 0; p < a.size(); ++p) {
    EXPECT_EQ(a.x[p], b.x[p]) << "point " << p;
    EXPECT_EQ(a.v[p], b.v[p]) << "point " << p;
    EXPECT_EQ(a.sigma[p].xx, b.sigma[p].xx) << "point " << p;
    EXPECT_EQ(a.eps_p[p], b.eps_p[p]) << "point " << p;
    largest_speed = std::max(largest_speed, a.v[p].norm());
  }
  EXPECT_GT(largest_speed, 0.01) << "the block should be collapsing, or the test checks nothing";
  EXPECT_EQ(resumed.energies().residual, uninterrupted.energies().residual);
}

// The same with points splitting before and after the save: the saved state holds more points
// than the scene seeds, their edges and ids, and the resumed run splits the same points at the
// same steps. The block (c = 0, free on its right) yields in its gravity relaxation already, so
// its points are stretched at release: a limit 1 % above the spacing at seeding (0.025 m) splits
// most of them in the first two steps (180 splits) and a few more later (8 in the next 98).
TEST(RestoreState, ResumedRunEqualsUninterruptedRunBitwiseWhenPointsSplit) {
  domain::Scene scene = collapsing_block();
  scene.grid.split_spacing = 1.01 * 0.025;
  core::Simulation uninterrupted(scene);
  uninterrupted.form_initial_state();
  core::Simulation first_half(scene);
  first_half.form_initial_state();
  for (int k = 0; k < 2; ++k) {
    uninterrupted.step();
    first_half.step();
  }
  const long split_before_save = first_half.points_split();
  ASSERT_GT(split_before_save, 0) << "no point split before the save: the test checks nothing";
  core::Simulation resumed(scene);
  resumed.restore(first_half.state());
  EXPECT_EQ(resumed.points_split(), split_before_save);
  for (int k = 0; k < 98; ++k) {
    uninterrupted.step();
    resumed.step();
  }
  ASSERT_GT(uninterrupted.points_split(), split_before_save) << "no point split after the save";
  EXPECT_EQ(resumed.points_split(), uninterrupted.points_split());
  const auto& a = uninterrupted.points();
  const auto& b = resumed.points();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t p = 0; p < a.size(); ++p) {
    EXPECT_EQ(a.id[p], b.id[p]) << "point " << p;
    EXPECT_EQ(a.x[p], b.x[p]) << "point " << p;
    EXPECT_EQ(a.v[p], b.v[p]) << "point " << p;
    EXPECT_EQ(a.domain[p], b.domain[p]) << "point " << p;
    EXPECT_EQ(a.sigma[p].xx, b.sigma[p].xx) << "point " << p;
  }
  EXPECT_EQ(resumed.energies().residual, uninterrupted.energies().residual);
  // The energy guard's scale is the one summed at release, not one summed again over the split and
  // reordered points (which may differ in its last bits).
  EXPECT_EQ(std::bit_cast<std::uint64_t>(resumed.state().energy_scale),
            std::bit_cast<std::uint64_t>(uninterrupted.state().energy_scale));
}

// A step that a guard stops leaves the whole state as it was before it (core's guarantee, which
// the failed run's checkpoint relies on: docs/checkpoint.md), the walls' accounts and the grid's
// mass error included: the step collapse's block with a forced step five times the stable one
// (h / c_p = 1.7 ms here; 8.5 ms), linear shape functions and PIC, which a guard stops within a
// few steps. The reference is the state() taken before the failing step.
TEST(RestoreState, AStepAGuardStopsLeavesTheStateAsBeforeIt) {
  domain::Scene scene = collapsing_block();
  scene.grid.shape = config::ShapeFunction::linear;
  scene.config.solver.transfer = config::VelocityTransfer::pic;
  scene.config.solver.debug_time_step = 8.5e-3;
  core::Simulation simulation(scene);
  simulation.form_initial_state();
  core::SimulationState before = simulation.state();
  bool stopped = false;
  for (int k = 0; k < 2000 && !stopped; ++k) {
    before = simulation.state();
    try {
      simulation.step();
    } catch (const core::SimulationError&) {
      stopped = true;
    }
  }
  ASSERT_TRUE(stopped) << "no guard stopped the run: the test checks nothing";
  const core::SimulationState after = simulation.state();
  const auto same = [](double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); };
  EXPECT_EQ(after.n_steps, before.n_steps);
  EXPECT_TRUE(same(after.time, before.time));
  EXPECT_TRUE(same(after.grid_mass_error, before.grid_mass_error));
  EXPECT_TRUE(same(after.internal_work, before.internal_work));
  EXPECT_TRUE(same(after.transfer_dissipation, before.transfer_dissipation));
  ASSERT_EQ(after.walls.size(), before.walls.size());
  for (std::size_t w = 0; w < after.walls.size(); ++w) {
    EXPECT_TRUE(same(after.walls[w].normal_force, before.walls[w].normal_force)) << after.walls[w].wall.name;
    EXPECT_TRUE(same(after.walls[w].dissipated, before.walls[w].dissipated)) << after.walls[w].wall.name;
    EXPECT_TRUE(same(after.walls[w].work, before.walls[w].work)) << after.walls[w].wall.name;
  }
  ASSERT_EQ(after.points.size(), before.points.size());
  for (std::size_t p = 0; p < after.points.size(); ++p) {
    EXPECT_EQ(after.points.x[p], before.points.x[p]) << "point " << p;
    EXPECT_EQ(after.points.v[p], before.points.v[p]) << "point " << p;
  }
}

TEST(RestoreState, StateOfAnotherSceneIsRefused) {
  const domain::Scene scene = collapsing_block();
  core::Simulation simulation(scene);
  simulation.form_initial_state();
  core::SimulationState state = simulation.state();
  state.points = core::Points{};  // a state with no points cannot belong to this scene
  core::Simulation other(scene);
  EXPECT_THROW(other.restore(state), std::invalid_argument);
}

}  // namespace
}  // namespace runout
