// Stability of the explicit step over the range of settings a user may choose (docs/robustness.md,
// "Stability suite"): the step collapse (H = 0.4 m, a = 2, phi = 30 deg, E = 10 MPa, h = H/16)
// and one change at a time from it. Each case runs a short window with the automatic time step
// and checks, at every step:
// - the time step is CFL h / (c_p + max |v_p|), c_p = sqrt(E (1 - nu) / ((1 + nu)(1 - 2 nu)) / rho)
//   computed here by hand (docs/theory.md, "One explicit step"); at release (no motion) it is
//   CFL h / c_p;
// - every position, velocity and stress is finite, every point is still inside the grid and none
//   is lost (and no guard throws: any core::SimulationError fails the case);
// - the energy residual (Energies::residual: what no account explains, once the transfers' and the
//   walls' losses are measured) stays below 5 % of the work gravity has done so far (below,
//   "Energy residual", for the measure and its floor);
// - no energy is created beyond 1 % of the energy at release (below, "Energy created").
// The table of docs/robustness.md comes from the line each case prints (columns in
// docs/robustness.md):
//   ctest --test-dir BUILD -R Stability --output-on-failure -V | grep '^| '
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <string>

#include "core/simulation.hpp"
#include "domain/scene.hpp"
#include "verification/core/lab_scene.hpp"

namespace runout {
namespace {

constexpr double height = 0.4;          // m
constexpr double density = 1600.0;      // kg/m3
constexpr double poisson_ratio = 0.3;
constexpr double gravity = 9.81;        // m/s2
constexpr double cfl = 0.3;             // solver.cfl's default

struct StabilityCase {
  std::string name;
  double youngs_modulus = 10.0e6;       // Pa
  double aspect_ratio = 2.0;
  double cohesion = 1.0;                // Pa (the laboratory material: c = 1 Pa)
  double cell_size = height / 16.0;     // target; the scene rounds it to a whole number across L
  int end_wall_cells = 0;               // > 0: the end wall this many cells beyond the column
  int top_cells = 0;                    // > 0: the grid's top this many cells above the column
  double window = 0.3;                  // s of simulated time after release
  double grain_diameter = 0.0;          // m; > 0: the friction of [material.inertial] (mu(I), glass beads)
};

std::ostream& operator<<(std::ostream& out, const StabilityCase& c) { return out << c.name; }

config::SiteConfig site_of(const StabilityCase& c) {
  config::SiteConfig site;
  site.name = "stability_" + c.name;
  site.step.height = height;
  site.step.aspect_ratio = c.aspect_ratio;
  site.grid.cell_size = c.cell_size;
  site.solver.threads = 1;
  site.solver.cfl = cfl;
  config::MaterialConfig material;
  material.name = "granular";
  material.density = density;
  material.youngs_modulus = c.youngs_modulus;
  material.poisson_ratio = poisson_ratio;
  material.cohesion = c.cohesion;
  material.friction_angle = 30.0 * M_PI / 180.0;
  material.tension_cutoff = 0.0;        // as materials/granular_phi30.toml
  material.grain_diameter = c.grain_diameter;
  site.materials = {material};
  return site;
}

domain::Scene scene_of(const StabilityCase& c) {
  domain::Scene scene = domain::build_scene(site_of(c));
  const double h = scene.grid.cell_size;
  const int cells_across = static_cast<int>(std::lround(scene.length_initial / h));
  if (c.end_wall_cells > 0) {
    // Closer than step.domain_length_m allows (two cells): the end wall moved by hand.
    scene.grid.n_cells_x = cells_across + c.end_wall_cells;
    for (auto& wall : scene.walls) {
      if (wall.name == "end wall") wall.position = scene.grid.n_cells_x * h;
    }
  }
  if (c.top_cells > 0) scene.grid.n_cells_z = static_cast<int>(std::lround(height / h)) + c.top_cells;
  // The guard on created energy is off: it would stop the run at solver.energy_rise_limit, so the
  // test's own measure of the same quantity could never be the check that fails.
  scene.config.solver.energy_rise_limit = std::numeric_limits<double>::infinity();
  return scene;
}

struct Extremes {
  double residual_ratio = 0.0;   // max |residual| / max(gravity work so far, floor)
  double unaccounted_ratio = 0.0;  // the same for residual + transfer dissipation (no transfer account)
  double energy_rise = 0.0;      // max created energy / energy at release
  double gravity_work = 0.0;     // at the end of the window, J/m
  double floor = 0.0;            // J/m
  long steps = 0;
};

// Runs one case, asserting (fatally) the time step, finiteness, every point kept and no guard
// tripped, and measures the two energy extremes.
void run_case(const StabilityCase& c, Extremes& worst) {
  const domain::Scene scene = scene_of(c);
  core::Simulation simulation(scene);
  const std::size_t n_points = simulation.points().size();  // as seeded; stretched points split since
  ASSERT_GT(n_points, 0u);
  simulation.form_initial_state();

  // The cell size as build_step_collapse rounds it: L_ini a whole number of cells (at least one).
  const double width = height / c.aspect_ratio;
  const double h = width / std::max(1.0, std::round(width / c.cell_size));
  ASSERT_NEAR(simulation.grid().geometry.cell_size, h, 1e-15 * h);
  // P-wave modulus of plane strain, M = K + 4G/3 = E (1 - nu) / ((1 + nu)(1 - 2 nu)).
  const double nu = poisson_ratio;
  const double p_wave_speed = std::sqrt(c.youngs_modulus * (1.0 - nu) / ((1.0 + nu) * (1.0 - 2.0 * nu)) / density);

  // Energy at release, the guard's reference: potential above the grid's lowest corner (z = 0,
  // the base) plus the elastic energy; nothing moves yet.
  const auto& points = simulation.points();
  double potential_above_base = 0.0;
  for (std::size_t p = 0; p < n_points; ++p) potential_above_base += points.mass[p] * gravity * points.x[p].y();
  const double energy_at_release = potential_above_base + simulation.energies().elastic;

  // Energy residual: |residual| against the largest gravity work so far. At release gravity has
  // done no work, and in the first steps the residual is the elastic waves' (the gate removal's)
  // share, so the ratio needs a floor: 1 % of the column's potential above the base, the gravity
  // work of a fall of its centre of mass by 1 % of H/2 (2 mm here), before which the collapse has
  // not begun and a ratio to it says nothing about the flow. Where gravity work exceeds the floor
  // the measure is exactly |residual| / W_g(so far).
  worst.floor = 0.01 * potential_above_base;
  double largest_gravity_work = 0.0;

  // Energy created, as the guard measures it (solver.energy_rise_limit): kinetic + potential +
  // internal work - kinetic at release - wall work. With no moving wall, -residual equals that
  // plus the contact and transfer dissipations (Energies: residual = K0 - (K + P + W_int +
  // D_contact + D_transfer)), so the guard's measure is -residual - D_contact - D_transfer,
  // asserted here from energies() alone.

  const auto& geometry = simulation.grid().geometry;
  try {
    while (simulation.time() < c.window) {
      double fastest = 0.0;
      for (std::size_t p = 0; p < points.size(); ++p) fastest = std::max(fastest, points.v[p].norm());
      const double expected_dt = cfl * h / (p_wave_speed + fastest);
      const double dt = simulation.step();
      ++worst.steps;
      // The same formula evaluated in another order: round-off only (1e-12).
      ASSERT_NEAR(dt, expected_dt, 1e-12 * expected_dt) << "step " << worst.steps << " at t = " << simulation.time();
      if (worst.steps == 1) ASSERT_NEAR(dt, cfl * h / p_wave_speed, 1e-12 * dt) << "at release";

      ASSERT_EQ(points.size(), n_points + simulation.points_split()) << "a point was lost";
      for (std::size_t p = 0; p < points.size(); ++p) {
        const auto& s = points.sigma[p];
        ASSERT_TRUE(std::isfinite(points.x[p].x()) && std::isfinite(points.x[p].y()) &&
                    std::isfinite(points.v[p].x()) && std::isfinite(points.v[p].y()) && std::isfinite(s.xx) &&
                    std::isfinite(s.zz) && std::isfinite(s.xz) && std::isfinite(s.yy))
            << "point " << p << " at t = " << simulation.time();
        ASSERT_TRUE(geometry.inside(points.x[p])) << "point " << p << " at t = " << simulation.time();
      }

      const core::Energies e = simulation.energies();
      ASSERT_TRUE(std::isfinite(e.residual));
      largest_gravity_work = std::max(largest_gravity_work, e.gravity_work);
      worst.residual_ratio =
          std::max(worst.residual_ratio, std::abs(e.residual) / std::max(largest_gravity_work, worst.floor));
      worst.unaccounted_ratio = std::max(worst.unaccounted_ratio, std::abs(e.residual + e.transfer_dissipation) /
                                                                      std::max(largest_gravity_work, worst.floor));
      double wall_work = 0.0;
      for (const auto& wall : simulation.walls()) wall_work += wall.work;
      ASSERT_EQ(wall_work, 0.0) << "no wall of the step collapse moves";
      worst.energy_rise = std::max(
          worst.energy_rise, (-e.residual - e.contact_dissipation - e.transfer_dissipation) / energy_at_release);
    }
  } catch (const core::SimulationError& error) {
    FAIL() << "a guard stopped the run after " << worst.steps << " steps: " << error.what();
  }
  const core::Energies at_end = simulation.energies();
  worst.gravity_work = at_end.gravity_work;
  const double residual_at_end = at_end.residual / std::max(largest_gravity_work, worst.floor);
  ASSERT_EQ(simulation.points().size(), n_points + simulation.points_split());

  // The affine kinetic energy the points hold at the end, 1/2 m_p tr(C_p D_p C_p^T) with D_p = h^2/4 I
  // for quadratic B-splines (Jiang et al. 2015, eq. 23): the transfer account counts it as the
  // points' (docs/theory.md, "Energies"), Energies::kinetic does not, so the residual holds it.
  double affine_energy = 0.0;
  for (std::size_t p = 0; p < points.size(); ++p) {
    affine_energy += 0.5 * points.mass[p] * 0.25 * h * h * points.C[p].squaredNorm();
  }

  char row[400];
  std::snprintf(row, sizeof row,
                "| %s | %.3g | %.0f | %ld | %.2f | %.3g | %.2f %% | %.3g | %.2f %% | %.2f %% | %.3g | %.3g | %.3g | %.3f %% |",
                c.name.c_str(), h, p_wave_speed, worst.steps, c.window, worst.gravity_work / worst.floor,
                100.0 * worst.unaccounted_ratio, at_end.transfer_dissipation / worst.floor,
                100.0 * worst.residual_ratio, 100.0 * residual_at_end, affine_energy / worst.floor,
                at_end.plastic_dissipation / worst.floor, at_end.contact_dissipation / worst.floor,
                100.0 * worst.energy_rise);
  std::cout << row << std::endl;
  ::testing::Test::RecordProperty("residual_over_gravity_work", std::to_string(worst.residual_ratio));
  ::testing::Test::RecordProperty("energy_rise_over_energy_at_release", std::to_string(worst.energy_rise));
}

class Stability : public ::testing::TestWithParam<StabilityCase> {};

// The guards' own measures: the automatic step, finite values, every point kept, no guard
// tripped (run_case), and no energy created beyond 1 % of the energy at release: the default of
// solver.energy_rise_limit, whose guard is off in these runs (scene_of) so that this is the check.
TEST_P(Stability, AutomaticStepIsStableAndCreatesNoEnergy) {
  Extremes worst;
  run_case(GetParam(), worst);
  if (HasFatalFailure()) return;
  EXPECT_LE(worst.energy_rise, 0.01);
}

// The tolerance: a residual within 5 % of the work gravity has done. The transfers lose
// 3-22 % of it at h = H/16 (Energies::transfer_dissipation, measured at each transfer); what is
// left is what docs/theory.md ("Energies") derives: the affine kinetic energy the points hold
// (up to 1.5 %: Energies::kinetic leaves it out), the explicit step's own 0.5 dt^2 |f|^2 / m a step
// (below 0.05 %), the stress power F-bar books apart from the grid's forces (the largest for the
// standing c = 50 kPa column, whose gravity work is half the floor) and the nodes two walls count.
// Measured 0.06-2.2 % (docs/robustness.md): the 5 % is met with a margin of more than 2, and it
// is not met by construction: with the walls' account on the step's mean velocity instead of the
// end velocity the column one cell from the end wall gave -6.7 %, and no residual is an identity of
// the accounts (TransferDissipation.FreeFallLeavesItsTimeStepErrorInTheResidual).
TEST_P(Stability, ResidualWithinFivePercentOfGravityWork) {
  Extremes worst;
  run_case(GetParam(), worst);
  if (HasFatalFailure()) return;
  EXPECT_LT(worst.residual_ratio, 0.05);
}

// The walls' energy account (core/boundary.cpp) for material at rest on the base: an elastic block
// standing on a frictional base (after the damped relaxation) is at rest, so the base removes no
// energy and nothing is lost: the reference is zero. The account that charged the kinetic energy
// before the wall minus after counted the impulse the base takes back every step from material
// at rest on it, 0.5 (dt f)^2 / m on each base node, f there being the weight of the block above
// the node (the stress's push on it), not the node's own: over these 2000 steps (dt = 8.2e-5 s)
// it gave 0.70 J/m, 1.1e-2 of m g H / 2 = 63 J/m (measured before the change, 2026-12-13; the
// standing c = 50 kPa column of the suite accrued 5 times its gravity work so). The tolerance,
// 1e-5 of m g H / 2, leaves room for the block's residual elastic vibration (relaxation stops at
// an out-of-balance force of 1e-3 of its weight) and is 1000 times below that old error.
TEST(ContactAccount, MaterialAtRestOnTheBaseLosesNoEnergy) {
  const double h = 0.025, width = 0.2, block_height = 0.2;
  domain::Scene scene = testing::block_scene(testing::elastic_material(density, 10.0e6, poisson_ratio), h, 16, 12,
                                             0.1, width, block_height);
  scene.gravity = Vec2(0.0, -gravity);
  scene.walls = {testing::contact_wall("base", 1, 0.0, +1, std::tan(30.0 * M_PI / 180.0))};
  scene.config.solver.threads = 1;
  core::Simulation simulation(scene);
  simulation.form_initial_state();
  for (int k = 0; k < 2000; ++k) simulation.step();
  const double mass = density * width * block_height;
  const double scale = mass * gravity * block_height / 2.0;
  const core::Energies e = simulation.energies();
  RecordProperty("contact_dissipation_over_mgH2", std::to_string(e.contact_dissipation / scale));
  RecordProperty("residual_over_mgH2", std::to_string(e.residual / scale));
  EXPECT_LT(std::abs(e.contact_dissipation), 1e-5 * scale);
  EXPECT_LT(std::abs(e.residual), 1e-5 * scale);
}

StabilityCase with(std::string name, void (*change)(StabilityCase&)) {
  StabilityCase c;
  c.name = std::move(name);
  change(c);
  return c;
}

// Windows: 0.3 s (1.5 t_c, t_c = sqrt(H/g) = 0.2 s: the column has slumped, the front is
// running) where the step allows it; the stiff materials' step is sqrt(E / 10 MPa) times shorter,
// so their windows are shorter (a few 10^4 steps each).
INSTANTIATE_TEST_SUITE_P(
    OneChangeAtATime, Stability,
    ::testing::Values(with("base", [](StabilityCase&) {}),
                      with("E_1MPa", [](StabilityCase& c) { c.youngs_modulus = 1.0e6; }),
                      with("E_100MPa", [](StabilityCase& c) { c.youngs_modulus = 100.0e6; }),
                      with("E_10GPa", [](StabilityCase& c) {
                        c.youngs_modulus = 10.0e9;
                        c.window = 0.05;
                      }),
                      with("E_100GPa", [](StabilityCase& c) {
                        c.youngs_modulus = 100.0e9;
                        c.window = 0.02;
                      }),
                      with("a_0p6", [](StabilityCase& c) { c.aspect_ratio = 0.6; }),
                      with("a_20", [](StabilityCase& c) {
                        c.aspect_ratio = 20.0;
                        c.cell_size = 0.01;   // L = 0.02 m, two cells across
                      }),
                      with("c_0", [](StabilityCase& c) { c.cohesion = 0.0; }),
                      with("c_50kPa", [](StabilityCase& c) { c.cohesion = 50.0e3; }),
                      with("one_cell_wide", [](StabilityCase& c) { c.aspect_ratio = 16.0; }),
                      with("end_wall_1_cell", [](StabilityCase& c) { c.end_wall_cells = 1; }),
                      with("top_1_cell", [](StabilityCase& c) { c.top_cells = 1; }),
                      with("base_h32", [](StabilityCase& c) { c.cell_size = height / 32.0; }),
                      with("base_h8", [](StabilityCase& c) { c.cell_size = height / 8.0; }),
                      // The rate-dependent friction at its largest viscosity here, 10 mm grains:
                      // friction_rise d sqrt(rho p) / I0 <= 29 Pa s (docs/theory.md), whose explicit
                      // bound rho h^2 / (4 eta) = 8.5e-3 s is 100 times the CFL step.
                      with("mu_I_10mm_grains", [](StabilityCase& c) { c.grain_diameter = 0.01; })),
    [](const ::testing::TestParamInfo<StabilityCase>& info) { return info.param.name; });

}  // namespace
}  // namespace runout
