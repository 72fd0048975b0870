// MUSL's strain rate (Sulsky et al. 1994, "modified update stress last"): after the grid update,
// the points' new momenta are mapped to the grid afresh and the velocity gradient taken from those
// nodal velocities. For a block moving with an affine velocity field v = (rate (x - x_c), 0) the
// nodal velocities are that field wherever a node sees the whole B-spline (or linear) stencil of
// points, so an interior point's stress grows in one step by the plane-strain Hooke increment of
// the strain e = ln(1 + dt rate) (the logarithmic increment, docs/theory.md): d sigma_xx =
// (lambda + 2 G) e, d sigma_zz = d sigma_yy = lambda e, exactly up to round-off (the objective update of a pure stretch has no rotation and F-bar
// averages a uniform volume change to itself). Mapping the momenta on top of the first
// transfer's (not cleared) would double the nodal velocities and the increment.
#include <gtest/gtest.h>

#include <cmath>

#include "core/simulation.hpp"
#include "verification/core/lab_scene.hpp"

namespace runout {
namespace {

class MuslStrainRate : public ::testing::TestWithParam<config::ShapeFunction> {};

TEST_P(MuslStrainRate, AnAffineStretchGivesHookesIncrementInTheInterior) {
  const double E = 1.0e7, nu = 0.3, rate = 0.5;  // 1/s
  const double h = 0.05;
  // A 0.6 m x 0.6 m block in the middle of a 2 m x 1.6 m grid, clear of every edge (no walls).
  domain::Scene scene = testing::block_scene(testing::elastic_material(1600.0, E, nu), h, 40, 32, 0.7, 0.6, 0.6);
  for (auto& vertex : scene.zones[0].polygon.vertices) vertex.y() += 0.5;
  scene.walls = {};
  scene.config.solver.scheme = config::TransferScheme::musl;
  scene.config.grid.shape = GetParam();
  scene.config.solver.transfer = config::VelocityTransfer::apic;
  scene.config.initial.relaxation_max_steps = 0;  // no relaxation: the state is set below
  core::Simulation simulation(scene);
  simulation.form_initial_state();
  core::SimulationState state = simulation.state();
  const double x_c = 1.0;
  Mat2 gradient = Mat2::Zero();
  gradient(0, 0) = rate;
  for (std::size_t p = 0; p < state.points.size(); ++p) {
    state.points.v[p] = Vec2(rate * (state.points.x[p].x() - x_c), 0.0);
    state.points.C[p] = gradient;  // APIC's affine part of the field
    state.points.sigma[p] = Sym3{};  // unstressed: the increment is the stress after the step
  }
  simulation.restore(state);
  const double dt = simulation.step();
  const double lambda = E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
  const double G = E / (2.0 * (1.0 + nu));
  const double strain = std::log1p(dt * rate);
  int interior = 0;
  const auto& points = simulation.points();
  for (std::size_t p = 0; p < points.size(); ++p) {
    // Two cells inside every side of the block: the stencil's nodes see only full cells.
    const Vec2 x = points.x[p];
    if (x.x() < 0.7 + 2 * h || x.x() > 1.3 - 2 * h || x.y() < 0.5 + 2 * h || x.y() > 1.1 - 2 * h) continue;
    ++interior;
    // Round-off of sums of ~10 terms of size E strain: 1e-9 of the increment.
    const double tolerance = 1e-9 * (lambda + 2 * G) * strain;
    EXPECT_NEAR(points.sigma[p].xx, (lambda + 2 * G) * strain, tolerance) << "point " << p;
    EXPECT_NEAR(points.sigma[p].zz, lambda * strain, tolerance) << "point " << p;
    EXPECT_NEAR(points.sigma[p].yy, lambda * strain, tolerance) << "point " << p;
    EXPECT_NEAR(points.sigma[p].xz, 0.0, tolerance) << "point " << p;
  }
  EXPECT_GT(interior, 100) << "the test checks too few points";
}

INSTANTIATE_TEST_SUITE_P(Shapes, MuslStrainRate,
                         ::testing::Values(config::ShapeFunction::bspline2, config::ShapeFunction::linear));

}  // namespace
}  // namespace runout
