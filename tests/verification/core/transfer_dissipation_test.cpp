// The transfers' energy account (Energies::transfer_dissipation; docs/theory.md, "Energies") is
// measured at each transfer, not inferred from the other accounts: these cases have closed forms
// for the kinetic energy the point-grid transfers lose, and one (free fall) has a residual the
// transfers do not explain, which the account must leave in the residual.
//
// Every case starts from zero stress and, but for free fall, no gravity, so that in the first step
// no nodal force acts: the grid update leaves the projected nodal velocities as they are, and the
// kinetic energy the points lose in that step is the transfers' alone.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "core/simulation.hpp"
#include "domain/scene.hpp"
#include "verification/core/lab_scene.hpp"

namespace runout {
namespace {

constexpr double density = 1600.0;   // kg/m3
constexpr double youngs_modulus = 10.0e6;
constexpr double poisson_ratio = 0.3;

struct Transfer {
  config::ShapeFunction shape;
  config::VelocityTransfer velocity;
  std::string name;
  double flip = 0.0;   // solver.flip_fraction
};

const Transfer all_transfers[] = {
    {config::ShapeFunction::bspline2, config::VelocityTransfer::apic, "bspline2 apic"},
    {config::ShapeFunction::bspline2, config::VelocityTransfer::pic, "bspline2 pic"},
    {config::ShapeFunction::linear, config::VelocityTransfer::apic, "linear apic"},
    {config::ShapeFunction::linear, config::VelocityTransfer::pic, "linear pic"},
    {config::ShapeFunction::bspline2, config::VelocityTransfer::apic, "bspline2 apic flip 0.9", 0.9},
    {config::ShapeFunction::linear, config::VelocityTransfer::pic, "linear pic flip 1", 1.0},
};

// An elastic block (or none, for points added by hand) far from the grid's edges, no walls, zero
// stress: no gravity and the K0 method (zero overburden; the relaxation ends at its first step),
// or, with gravity, one relaxation step from zero stress (a uniform fall: the stress stays zero),
// after which release zeroes the velocities.
domain::Scene free_scene(const Transfer& transfer, double cell_size, int n_cells, double x0, double size,
                         const Vec2& gravity = Vec2::Zero()) {
  domain::Scene scene = testing::block_scene(testing::elastic_material(density, youngs_modulus, poisson_ratio),
                                             cell_size, n_cells, n_cells, x0, size, size);
  for (auto& vertex : scene.zones.front().polygon.vertices) vertex.y() += x0;  // off the grid's edge
  if (size == 0.0) scene.zones.clear();
  scene.walls.clear();
  scene.gravity = gravity;
  scene.config.initial.method = gravity.isZero() ? config::InitialStress::k0 : config::InitialStress::gravity;
  scene.config.initial.relaxation_max_steps = 1;
  scene.grid.shape = transfer.shape;
  scene.config.solver.transfer = transfer.velocity;
  scene.config.solver.flip_fraction = transfer.flip;
  scene.config.solver.threads = 1;
  return scene;
}

double kinetic_energy(const core::Points& points) {
  double energy = 0.0;
  for (std::size_t p = 0; p < points.size(); ++p) energy += 0.5 * points.mass[p] * points.v[p].squaredNorm();
  return energy;
}

// Sets the points in motion after release, as a state the run had at release (so that the
// energy accounts and the guard take this kinetic energy as the energy at release).
void set_velocities(core::Simulation& simulation, const std::vector<Vec2>& velocities) {
  core::SimulationState state = simulation.state();
  state.points.v = velocities;
  const double kinetic = kinetic_energy(state.points);
  state.energy_scale += kinetic - state.kinetic_at_release;  // the guard's scale holds it too
  state.kinetic_at_release = kinetic;
  simulation.restore(state);
}

// Two points at one place (anywhere inside a cell), masses m_a = 4 kg/m and m_b = 2.4 kg/m,
// velocities v_a and v_b, set in motion as at release.
struct TwoPointsAtOnePlace {
  static constexpr double area_a = 0.0025, area_b = 0.0015;
  const double m_a = density * area_a, m_b = density * area_b;
  const Vec2 v_a{1.5, -0.5}, v_b{-0.5, 1.0};
  std::unique_ptr<core::Simulation> simulation;

  explicit TwoPointsAtOnePlace(const Transfer& transfer)
      : simulation(std::make_unique<core::Simulation>(free_scene(transfer, 0.1, 8, 0.0, 0.0))) {
    const Vec2 place(0.3617, 0.4282);
    simulation->mutable_points() = core::Points{};
    simulation->mutable_points().add(place, area_a, density, 0, 0);
    simulation->mutable_points().add(place, area_b, density, 0, 0);
    simulation->form_initial_state();
    set_velocities(*simulation, {v_a, v_b});
  }
  // What their perfectly inelastic collision loses, and their momentum-weighted mean velocity.
  double collision_loss() const { return 0.5 * m_a * m_b / (m_a + m_b) * (v_a - v_b).squaredNorm(); }
  Vec2 mean() const { return (m_a * v_a + m_b * v_b) / (m_a + m_b); }
};

// A uniform velocity field loses nothing: points-to-grid gives every node with mass the common
// velocity (a weighted mean of equal vectors), no force acts (zero stress, and the velocity
// gradient sum_i v grad w_ip = v (sum_i grad w_ip)^T = 0 keeps it zero), and grid-to-points
// returns it with C_p = (sum_i w_ip v (x_i - x_p)^T) D_p^-1 = 0 (the weights' first moment is
// zero). The reference is 0; what the account can show instead is round-off: each step takes the
// difference of sums of about K = 1/2 M |v|^2 over ~100 points and ~200 nodes, 1e-14 K at most a
// step in double precision, so 1e-11 K over 200 steps.
TEST(TransferDissipation, UniformMotionLosesNothing) {
  for (const auto& transfer : all_transfers) {
    SCOPED_TRACE(transfer.name);
    core::Simulation simulation(free_scene(transfer, 0.025, 16, 0.1, 0.125));
    simulation.form_initial_state();
    set_velocities(simulation, std::vector<Vec2>(simulation.points().size(), Vec2(0.7, -0.3)));
    const double kinetic = kinetic_energy(simulation.points());
    for (int k = 0; k < 200; ++k) simulation.step();
    const core::Energies e = simulation.energies();
    RecordProperty("transfer_dissipation_over_K_" + transfer.name, std::to_string(e.transfer_dissipation / kinetic));
    EXPECT_LT(std::abs(e.transfer_dissipation), 1e-11 * kinetic);
    EXPECT_NEAR(e.kinetic, kinetic, 1e-11 * kinetic);  // and the points kept their energy
  }
}

// Two points at one place, masses m_a and m_b, velocities v_a and v_b: they have the same weights,
// so every node of their stencil gets the momentum-weighted mean v = (m_a v_a + m_b v_b) / (m_a +
// m_b), and points-to-grid loses what a perfectly inelastic collision of the two loses,
// 1/2 m_a m_b / (m_a + m_b) |v_a - v_b|^2 (the mean's kinetic energy subtracted from theirs).
// The nodal field is then uniform: grid-to-points gives both v and C = 0 and loses nothing, and
// so do the later steps (a uniform field, above). Round-off as above: 1e-12 of the loss.
TEST(TransferDissipation, TwoPointsAtOnePlaceLoseWhatTheirInelasticCollisionLoses) {
  for (const auto& transfer : all_transfers) {
    if (transfer.flip > 0.0) continue;  // FLIP keeps part of their relative velocity: the test below
    SCOPED_TRACE(transfer.name);
    TwoPointsAtOnePlace pair(transfer);
    const double collision_loss = pair.collision_loss();
    pair.simulation->step();
    EXPECT_NEAR(pair.simulation->energies().transfer_dissipation, collision_loss, 1e-12 * collision_loss);
    for (int k = 0; k < 20; ++k) pair.simulation->step();
    EXPECT_NEAR(pair.simulation->energies().transfer_dissipation, collision_loss, 1e-12 * collision_loss);
  }
}

// Two points of mass m in one cell of linear functions, at (1/4, 1/2) and (3/4, 1/2) of it, moving
// along x at +U and -U. In z both have weights (1/2, 1/2), so each node row sees the 1-D problem
// with half the masses, and the energies are those of 1-D. In x the weights are (3/4, 1/4) and
// (1/4, 3/4): the two node columns get masses m, m and velocities +U/2, -U/2 (nodal energy
// m U^2 / 4), so points-to-grid loses m U^2 - m U^2 / 4 = 3/4 m U^2.
// - PIC: the points get 3/4 U/2 - 1/4 U/2 = +U/4 and -U/4 (energy m U^2 / 16): grid-to-points
//   loses m U^2 / 4 - m U^2 / 16 = 3/16 m U^2, in all 15/16 m U^2.
// - APIC: the points get the same velocities and C_xx = (v_1 - v_0) / h = -U / h; with D_xx =
//   h^2 f (1 - f) = 3/16 h^2 the affine part holds 1/2 m U^2 3/16 a point, and the points keep
//   all the nodal energy (two nodes: the nodal field is exactly affine): grid-to-points loses
//   nothing, in all 3/4 m U^2. (Leaving the affine part out would book 3/16 m U^2 as lost here
//   and win it back at the next projection.)
// - A FLIP fraction f adds f (v_p - U/4 sign) = +-3/4 f U (no force: the nodal velocities are
//   the old ones): the points move at +-(1 + 3 f) U / 4, C unchanged, so the loss is m U^2 -
//   m ((1 + 3 f) U / 4)^2, less 3/16 m U^2 with APIC. With APIC and f = 1 that is -3/16 m U^2:
//   FLIP on top of APIC makes energy here (the points keep their own velocities and the affine
//   part too), and the account books it as a negative loss.
// Only the first step: afterwards the points' stress acts. The step's internal work (the elastic
// energy of the compression the nodal field starts, 9 % of m U^2 here) is taken at its end,
// before the next step's force takes it from the kinetic energy; with a FLIP fraction near 1 the
// points have not yet paid for it and the energy guard would stop the step, so the guard is off
// here (its own tests are elsewhere). Round-off: 1e-12 of m U^2.
TEST(TransferDissipation, TwoPointsInALinearCellLoseTheHandComputedEnergy) {
  for (const auto velocity : {config::VelocityTransfer::pic, config::VelocityTransfer::apic}) {
    for (const double flip : {0.0, 0.5, 1.0}) {
      const bool apic = velocity == config::VelocityTransfer::apic;
      SCOPED_TRACE(std::string(apic ? "apic" : "pic") + ", flip " + std::to_string(flip));
      const double h = 0.1, U = 0.8, area = 0.002;
      domain::Scene scene = free_scene({config::ShapeFunction::linear, velocity, "", flip}, h, 8, 0.0, 0.0);
      scene.config.solver.energy_rise_limit = std::numeric_limits<double>::infinity();
      core::Simulation simulation(scene);
      simulation.mutable_points() = core::Points{};
      simulation.mutable_points().add(Vec2(3.25 * h, 3.5 * h), area, density, 0, 0);
      simulation.mutable_points().add(Vec2(3.75 * h, 3.5 * h), area, density, 0, 0);
      simulation.form_initial_state();
      set_velocities(simulation, {Vec2(U, 0.0), Vec2(-U, 0.0)});
      const double m = density * area;
      const double speed = (1.0 + 3.0 * flip) * U / 4.0;
      const double expected = m * U * U - m * speed * speed - (apic ? 3.0 / 16.0 * m * U * U : 0.0);
      simulation.step();
      EXPECT_NEAR(simulation.energies().transfer_dissipation, expected, 1e-12 * m * U * U);
      EXPECT_NEAR(simulation.energies().kinetic, m * speed * speed, 1e-12 * m * U * U);
    }
  }
}

// FLIP, on the two points at one place above: the nodal field is the uniform mean v and no force
// acts, so the old and new nodal fields are equal and a FLIP fraction f gives each point
// v + f (v_p - v), C = 0. The points keep the share f of their velocities relative to the mean,
// hence f^2 of its energy, and the first step loses (1 - f^2) of the inelastic collision's loss.
// Only the first step: the points then move apart. Round-off: 1e-12 of that loss.
TEST(TransferDissipation, FlipFractionKeepsItsShareOfTheRelativeVelocity) {
  for (const auto& transfer : all_transfers) {
    if (transfer.flip > 0.0) continue;  // the fraction is the loop's
    for (const double flip : {0.5, 1.0}) {
      SCOPED_TRACE(transfer.name + ", flip " + std::to_string(flip));
      TwoPointsAtOnePlace pair({transfer.shape, transfer.velocity, "", flip});
      const double collision_loss = pair.collision_loss();
      pair.simulation->step();
      EXPECT_NEAR(pair.simulation->energies().transfer_dissipation, (1.0 - flip * flip) * collision_loss,
                  1e-12 * collision_loss);
      const core::Points& points = pair.simulation->points();
      for (std::size_t p = 0; p < points.size(); ++p) {
        const Vec2 expected = pair.mean() + flip * ((points.id[p] == 0 ? pair.v_a : pair.v_b) - pair.mean());
        EXPECT_NEAR((points.v[p] - expected).norm(), 0.0, 1e-12);
      }
    }
  }
}

// FLIP at a wall: one point in the first cell above a free-slip base, moving into it, no force.
// Its nodal field before the update is its own velocity v_p on every node of its stencil (C_p = 0:
// a uniform field), so FLIP's v_p + f sum w (v_i - v_p) = (1 - f) v_p + f sum w v_i: at f = 1 the
// PIC velocity sum w v_i, whatever the walls did to v_i. The reference is the PIC run of the same
// scene (flip 0: no FLIP code at all) to round-off; and the wall takes some of the approach speed
// (the mirror image's opposite normal velocity on the nodes inside), so the point moves into it
// slower than it came.
TEST(TransferDissipation, FlipFeelsTheWall) {
  for (const auto& transfer : all_transfers) {
    if (transfer.flip > 0.0) continue;  // the fraction is the loop's
    SCOPED_TRACE(transfer.name);
    const Vec2 v_p(0.5, -1.0);
    Vec2 after[2];
    for (const int k : {0, 1}) {
      domain::Scene scene = free_scene({transfer.shape, transfer.velocity, "", k == 0 ? 0.0 : 1.0}, 0.1, 8, 0.0, 0.0);
      scene.walls = {testing::mirror_wall("base", 1, 0.0, +1)};
      core::Simulation simulation(scene);
      simulation.mutable_points() = core::Points{};
      simulation.mutable_points().add(Vec2(0.3617, 0.0428), 0.0025, density, 0, 0);
      simulation.form_initial_state();
      set_velocities(simulation, {v_p});
      simulation.step();
      after[k] = simulation.points().v[0];
    }
    EXPECT_NEAR((after[1] - after[0]).norm(), 0.0, 1e-12) << after[1].transpose() << " against PIC " << after[0].transpose();
    EXPECT_GT(after[1].y(), v_p.y() + 0.1);
  }
}

// Free fall (a stress-free block under gravity, no walls): the transfers lose nothing (a uniform
// field, above), yet the explicit step does lose energy, and the residual must show it. With
// v' = v + g dt on every node and x' = x + dt v' at every point, a step changes the kinetic
// energy by M g.v dt + 1/2 M g^2 dt^2 and the potential by -M g.v' dt = -M g.v dt - M g^2 dt^2:
// the total falls by 1/2 M g^2 dt^2 a step (the potential takes the step's end velocity, the
// nodal update its mean). So the residual is sum 1/2 M g^2 dt_n^2 over the steps taken, about
// 1 % of the gravity work over 100 steps; round-off in K and P (1e-15 of M g^2 t^2, 1e-13 of the
// residual) is far inside 1e-9 of it.
TEST(TransferDissipation, FreeFallLeavesItsTimeStepErrorInTheResidual) {
  for (const auto& transfer : all_transfers) {
    SCOPED_TRACE(transfer.name);
    const Vec2 gravity(3.0, -9.0);   // the block is far from the grid's edges: any direction
    core::Simulation simulation(free_scene(transfer, 0.025, 16, 0.1, 0.125, gravity));
    simulation.form_initial_state();
    double mass = 0.0;
    for (double m : simulation.points().mass) mass += m;
    double expected = 0.0;
    for (int k = 0; k < 100; ++k) {
      const double dt = simulation.step();
      expected += 0.5 * mass * gravity.squaredNorm() * dt * dt;
    }
    const core::Energies e = simulation.energies();
    EXPECT_LT(std::abs(e.transfer_dissipation), 1e-11 * e.kinetic);
    EXPECT_NEAR(e.residual, expected, 1e-9 * expected);
    EXPECT_GT(expected, 1e-3 * e.gravity_work);   // not lost in round-off: ~1 % of the work
  }
}

}  // namespace
}  // namespace runout
