// A point whose grains have parted, alone in its stencil (docs/theory.md, "Opening and closing"):
// the case that ended the finest weak-layer runs of the validation study (docs/robustness.md,
// "Stability suite"), where a point flung ahead of the front grew to 1e8 times its volume.
//
// One point of a granular material (c = 1 Pa, phi = 30 deg as in the step collapse, and a tension
// cut-off t = 1 Pa so that the cut-off pulls) in a large grid, no gravity, no walls, moving at v
// with the affine velocity field C = lambda I of a spreading front (APIC). Alone, it is the only
// mass of its nodes, so the nodal field is its own affine field and grid-to-points hands C back:
// nothing but its stress changes C. Pulled apart, it sits at the cut-off, sigma = t I in the plane,
// and opens. The nodal forces f_i = -V sigma grad N_i then change C by
// dt/m sum_i f_i (x_i - x_p)^T D^-1 = -dt V t / (m D) I (sum_i grad N_i (x_i - x_p)^T = I; D = h^2 / 4
// for quadratic B-splines) and v not at all (sum_i grad N_i = 0). So the pull on C scales with the
// point's volume V. With the rules of docs/theory.md ("Opening and closing"):
// - it opens until V = 2 V0 (max_opening = ln 2, reached at t = ln 2 / (2 lambda) = 0.07 s),
//   pulled at no more than 2 t / (rho D) = 0.5 /s^2 till then, so lambda stays above 4.96 /s;
// - then it is separated: no stress from its next update on, so no force, and C and v stay as
//   they are; its volume is held at 2 V0.
// Without these rules (measured when this was written), V = V0 exp(2 lambda t) grew to 100 V0,
// and the pull, growing with it, turned the expansion round, to lambda = -2 /s at 1 s.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/simulation.hpp"
#include "material/material.hpp"
#include "verification/core/lab_scene.hpp"

namespace runout {
namespace {

TEST(PartedPoint, AlonePartedPointIsHeldAtTwiceItsVolume) {
  const double h = 0.1, density = 1600.0, t = 1.0, lambda = 5.0;
  const Vec2 v(0.3, 0.0);
  domain::Material granular = testing::mohr_coulomb_material(density, 10.0e6, 0.3, 1.0, 30.0);
  granular.model = make_mohr_coulomb(10.0e6, 0.3, 1.0, 30.0 * M_PI / 180.0, 0.0, t);
  domain::Scene scene = testing::block_scene(granular, h, 16, 16, 0.0, 0.0, 0.0);
  scene.zones.clear();
  scene.walls.clear();
  scene.gravity = Vec2::Zero();
  scene.config.initial.method = config::InitialStress::k0;
  scene.config.initial.relaxation_max_steps = 1;
  scene.config.solver.threads = 1;
  core::Simulation simulation(scene);
  const double area = 0.25 * h * h;
  simulation.mutable_points().add(Vec2(0.6, 0.8), area, density, 0, 0);
  simulation.form_initial_state();
  ASSERT_EQ(simulation.points().size(), 1u);

  core::SimulationState state = simulation.state();
  state.points.v = {v};
  state.points.C = {lambda * Mat2::Identity()};
  const double m = density * area, D = 0.25 * h * h;
  const double kinetic = 0.5 * m * (v.squaredNorm() + D * state.points.C[0].squaredNorm());
  state.energy_scale += kinetic - state.kinetic_at_release;  // the energy guard's scale holds it too
  state.kinetic_at_release = kinetic;
  simulation.restore(state);

  double largest = 0.0, separated_at = -1.0;
  Mat2 C_separated = Mat2::Zero();
  while (simulation.time() < 1.0) {
    simulation.step();
    const core::Points& point = simulation.points();
    largest = std::max(largest, point.volume(0) / area);
    if (separated_at < 0.0 && point.opening[0] == max_opening) separated_at = simulation.time();
    // The step after: the last force of its cut-off stress acted in this one.
    if (separated_at > 0.0 && C_separated.isZero() && point.sigma[0].xx == 0.0) C_separated = point.C[0];
  }
  const core::Points& point = simulation.points();
  // Twice the volume, and the elastic volume change at the cut-off on top: t / K ~ 1e-7.
  EXPECT_LE(largest, 2.0 * (1.0 + 1e-6));
  EXPECT_EQ(point.opening[0], max_opening);
  // Separated at t = ln 2 / (2 lambda) = 0.069 s; a step of ~3e-4 s moves it by less than 0.005 s
  // (the opening sums ln det DF exactly, docs/theory.md "Why the logarithm").
  EXPECT_NEAR(separated_at, std::log(2.0) / (2.0 * lambda), 0.005);
  EXPECT_GE(C_separated(0, 0), lambda - 2.0 * t / (density * D) * separated_at);
  EXPECT_LE(C_separated(0, 0), lambda);
  // From then on no stress and no force: C and v as they were, to rounding: each of the ~3000
  // steps rounds C (|C| = 5 /s) by a few ulps, 1e-14 at most, 3e-11 in all; 1e-10 (the cut-off's
  // pull would have moved C by 0.4 /s).
  EXPECT_EQ(point.sigma[0].xx, 0.0);
  EXPECT_EQ(point.sigma[0].xz, 0.0);
  EXPECT_LE((point.C[0] - C_separated).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_NEAR(point.v[0].x(), v.x(), 1e-12);
  EXPECT_NEAR(point.v[0].y(), v.y(), 1e-12);
}

// A point whose volume has gone (F = 0: how the fixed weak layer's a = 10 run at 3.125 mm ended
// before the logarithmic strain increment, docs/theory.md "Why the logarithm"), alone in its cell,
// so that F-bar's cell average is 0 / 0. The guard stops the run and says that a shorter step will
// not mend it, with the numbers that show why (det dF near 1, the volume 0), and names the point
// by its id.
TEST(PartedPoint, AVanishedVolumeIsReportedAsADefectNotAsAStepTooLong) {
  const double h = 0.1, density = 1600.0;
  domain::Scene scene = testing::block_scene(testing::mohr_coulomb_material(density, 10.0e6, 0.3, 1.0, 30.0), h, 16,
                                             16, 0.0, 0.0, 0.0);
  scene.zones.clear();
  scene.walls.clear();
  scene.config.initial.method = config::InitialStress::k0;
  scene.config.initial.relaxation_max_steps = 1;
  core::Simulation simulation(scene);
  simulation.mutable_points().add(Vec2(0.6, 0.8), 0.25 * h * h, density, 0, 0);
  simulation.form_initial_state();
  core::SimulationState state = simulation.state();
  state.points.J = {0.0};
  simulation.restore(state);
  try {
    simulation.step();
    FAIL() << "no guard stopped the step";
  } catch (const core::SimulationError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("point 0 (the frames' id;"), std::string::npos) << message;
    EXPECT_NE(message.find("inverted in one step"), std::string::npos) << message;
    EXPECT_NE(message.find("its volume 0 of its initial one"), std::string::npos) << message;
    EXPECT_NE(message.find("which a shorter step does not mend"), std::string::npos) << message;
    EXPECT_EQ(message.find("lower solver.cfl"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace runout
