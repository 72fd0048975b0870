// A sheet of the granular material, 0.5 m long and T thick (T = h/2, h, 2h, 4h with h = 12.5 mm),
// pushed along the flat base at u0 = 1 m/s and left to slide. Nothing but the base slows it, so
// its mean velocity falls linearly at the base's shear over its weight:
// - Coulomb base, mu = tan(phi_b): du/dt = -g tan(phi_b), whatever T (a rigid block's balance).
// - C2009's base, no slip under a weak layer (phi_b, c = 1 Pa, psi = 0) one cell thick, held up to
//   the layer's strength (base.no_slip_limit = "layer_strength"): the layer shears along the base
//   at its steady-shear strength, which for non-associated plane-strain Mohr-Coulomb flow at
//   psi = 0 is tau = c cos(phi_b) + sigma_n sin(phi_b) on the planes of zero extension (Davis 1968,
//   "Theories of plasticity and the failure of soil masses"), sigma_n = rho g T the sheet's weight:
//   du/dt = -(g sin(phi_b) + c cos(phi_b) / (rho T)), whether the grid resolves the layer's shear
//   or the layer, thinner than a cell, slips along the base at that strength.
// - Coulomb base stronger than the material's steady-shear strength (phi_b = 40 deg: tan 40 deg =
//   0.84 against sin 30 deg = 0.50), its friction limited by that strength (base.friction_limit =
//   "material_strength"): the material sheared along the base can carry no more than Davis's
//   strength of the material (phi = 30 deg, c = 1 Pa, psi = 0), so du/dt = -(g sin(phi) +
//   c cos(phi) / (rho T)), whatever T; pushed at 2 m/s, so that it still moves at the fit's end.
// Measured: the least-squares slope of the mean velocity over t = 0.05-0.3 s.
//
// Until 2026-12-21 the no-slip base held its lowest node row at rest whatever that took
// (base.no_slip_limit = "none"), and every sheet failed this, the ones thinner than two cells even at 25 %: such a sheet lies within
// that row's support, the base took most of its momentum in the first steps and APIC kept the rest
// as a linear shear from the base to the node above, which the points follow at a fraction of the
// node's speed (docs/validation_history.md, "A sheet ahead of the front"). Measured then (h = 12.5 mm),
// u at 0.05 s and |du/dt| against Davis's strength: T = h/2: 0.18 m/s, 0.380 m/s2 against 1.802
// (-78.9 %); T = h: 0.40 m/s, 0.802 against 1.753 (-54.2 %); T = 2h: 0.57 m/s, 1.331 against
// 1.728 (-23.0 %); T = 4h: 0.60 m/s, 2.048 against 1.715 (+19.4 %). With the layer's strength
// (2026-12-21): 0.91-0.92 m/s at 0.05 s for every T, and 1.796, 1.750, 1.728, 1.705 m/s2 (-0.3,
// -0.2, -0.0, -0.6 %). On the Coulomb base all four give 1.7278-1.7294 against
// g tan(phi_b) = 1.7298.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/simulation.hpp"
#include "domain/scene.hpp"
#include "verification/core/lab_scene.hpp"

namespace runout {
namespace {

constexpr double h = 0.0125;
constexpr double g = 9.81;
constexpr double density = 1600.0;     // granular_phi30
constexpr double layer_cohesion = 1.0;  // Pa, base.layer_cohesion_kPa's default
constexpr double cohesion = 1.0;        // Pa, granular_phi30
const double phi = 30.0 * M_PI / 180.0;  // granular_phi30, psi = 0
const double phi_b = 10.0 * M_PI / 180.0;
const double rough_phi_b = 40.0 * M_PI / 180.0;

struct Slide {
  double speed_after_transient = 0.0;  // mean velocity at t = 0.05 s, m/s
  double deceleration = 0.0;           // least-squares du/dt over t = 0.05-0.3 s, m/s2
};

double mean_velocity_x(const core::Points& points) {
  double mass = 0.0, momentum = 0.0;
  for (std::size_t p = 0; p < points.size(); ++p) {
    mass += points.mass[p];
    momentum += points.mass[p] * points.v[p].x();
  }
  return momentum / mass;
}

struct Base {
  config::BaseModel model = config::BaseModel::coulomb;
  double friction_angle = phi_b;
  config::NoSlipLimit no_slip_limit = config::NoSlipLimit::layer_strength;
  config::FrictionLimit friction_limit = config::FrictionLimit::none;
};

Slide slide_sheet(double thickness_cells, const Base& base, double push_speed = 1.0) {
  config::SiteConfig site = testing::step_collapse_site(h, 1.0);
  site.step.domain_length = 2.0;
  site.grid.seeding = config::Seeding::lattice;
  site.base.model = base.model;
  site.base.friction_angle = base.friction_angle;
  site.base.no_slip_limit = base.no_slip_limit;
  site.base.friction_limit = base.friction_limit;
  domain::Scene scene = domain::build_scene(site);
  // The sheet in place of the column, on the base alone (no back wall, gate or end wall near it).
  const double thickness = thickness_cells * h, x0 = 0.2, length = 0.5;
  scene.zones[0].polygon.vertices = {{x0, 0.0}, {x0 + length, 0.0}, {x0 + length, thickness}, {x0, thickness}};
  std::vector<domain::Wall> walls;
  for (const domain::Wall& wall : scene.walls) {
    if (wall.name == std::string("base")) walls.push_back(wall);
  }
  scene.walls = walls;
  scene.config.initial.relaxation_max_steps = 0;  // the K0 state of a layer at rest
  scene.config.solver.energy_rise_limit = 1e9;    // the guard's reference is taken before the push
  core::Simulation simulation(scene);
  simulation.form_initial_state();
  core::SimulationState state = simulation.state();
  for (std::size_t p = 0; p < state.points.size(); ++p) {
    state.points.v[p] = Vec2(push_speed, 0.0);
    state.points.C[p].setZero();
  }
  simulation.restore(state);
  std::vector<double> times, speeds;
  double next_sample = 0.05;
  while (simulation.time() < 0.3) {
    simulation.step();
    if (simulation.time() >= next_sample) {
      times.push_back(simulation.time());
      speeds.push_back(mean_velocity_x(simulation.points()));
      next_sample += 0.01;
    }
  }
  double t_mean = 0.0, u_mean = 0.0;
  for (std::size_t k = 0; k < times.size(); ++k) {
    t_mean += times[k] / times.size();
    u_mean += speeds[k] / times.size();
  }
  double tt = 0.0, tu = 0.0;
  for (std::size_t k = 0; k < times.size(); ++k) {
    tt += (times[k] - t_mean) * (times[k] - t_mean);
    tu += (times[k] - t_mean) * (speeds[k] - u_mean);
  }
  return {speeds.front(), -tu / tt};
}

class SlidingSheet : public ::testing::TestWithParam<double> {};

TEST_P(SlidingSheet, OnTheCoulombBaseDeceleratesAtGTanPhiB) {
  const Slide slide = slide_sheet(GetParam(), {});
  RecordProperty("deceleration_m_s2", std::to_string(slide.deceleration));
  // 1 %, as the block on the incline: the sheet's elastic vibration after the push (period ~1 ms)
  // averages out over the 0.25 s of the fit; the sheet still moves at 0.48 m/s at its end.
  EXPECT_NEAR(slide.deceleration, g * std::tan(phi_b), 0.01 * g * std::tan(phi_b));
}

class WeakLayerSheet : public ::testing::TestWithParam<double> {};

TEST_P(WeakLayerSheet, DeceleratesAtTheLayersStrength) {
  const Slide slide = slide_sheet(GetParam(), {.model = config::BaseModel::weak_layer});
  RecordProperty("speed_at_0.05_s_m_s", std::to_string(slide.speed_after_transient));
  RecordProperty("deceleration_m_s2", std::to_string(slide.deceleration));
  const double thickness = GetParam() * h;
  const double expected = g * std::sin(phi_b) + layer_cohesion * std::cos(phi_b) / (density * thickness);
  // 1 %, as on the Coulomb base: the sheet's elastic vibration after the push, averaged over the fit.
  EXPECT_NEAR(slide.deceleration, expected, 0.01 * expected);
  // The base takes no more of the sheet's momentum in its first steps than the strength allows:
  // u(0.05 s) = 1 m/s - 0.05 s x du/dt = 0.91 m/s; held whatever it takes, 0.18-0.60 m/s.
  EXPECT_NEAR(slide.speed_after_transient, 1.0 - 0.05 * expected, 0.02);
}

// The base held at rest whatever it takes (the model before 2026-12-21, kept as an option): the
// sheet half a cell thick loses most of its momentum at once, whatever the layer's strength.
TEST(WeakLayerSheetHeldWhateverItTakes, LosesMostOfItsMomentumInTheFirstSteps) {
  const Slide slide =
      slide_sheet(0.5, {.model = config::BaseModel::weak_layer, .no_slip_limit = config::NoSlipLimit::none});
  RecordProperty("speed_at_0.05_s_m_s", std::to_string(slide.speed_after_transient));
  // 0.18 m/s measured; the layer's strength alone would leave 0.91 m/s.
  EXPECT_LT(slide.speed_after_transient, 0.5);
}

class RoughBaseSheet : public ::testing::TestWithParam<double> {};

TEST_P(RoughBaseSheet, DeceleratesAtTheMaterialsStrengthWhereTheFrictionIsLimitedByIt) {
  const Slide slide = slide_sheet(
      GetParam(), {.friction_angle = rough_phi_b, .friction_limit = config::FrictionLimit::material_strength}, 2.0);
  RecordProperty("deceleration_m_s2", std::to_string(slide.deceleration));
  const double expected = g * std::sin(phi) + cohesion * std::cos(phi) / (density * GetParam() * h);
  // 1 %, as on the Coulomb base above: the elastic vibration after the push, averaged over the fit.
  // Measured (2026-12-22): 4.995, 4.948, 4.922, 4.910 against 4.992, 4.948, 4.927, 4.916. Unlimited
  // (base.friction_limit = "none") the base takes 7.03-7.05 m/s2 at every T, 41-43 % more, and more
  // than any plane of the material can carry (g tan(phi) = 5.66 m/s2), though less than
  // g tan(phi_b) = 8.23 m/s2. At phi_b = phi = 30 deg (tried, not a test) the unlimited base lets the
  // sheet slide as a block at g tan(phi_b), 5.649-5.663 m/s2; limited, 4.910-4.994 as here.
  EXPECT_NEAR(slide.deceleration, expected, 0.01 * expected);
}

std::string cells_name(const ::testing::TestParamInfo<double>& info) {
  return "cells_" + std::to_string(static_cast<int>(info.param * 10)) + "_tenths";
}
INSTANTIATE_TEST_SUITE_P(Thickness, SlidingSheet, ::testing::Values(0.5, 1.0, 2.0, 4.0), cells_name);
INSTANTIATE_TEST_SUITE_P(Thickness, WeakLayerSheet, ::testing::Values(0.5, 1.0, 2.0, 4.0), cells_name);
INSTANTIATE_TEST_SUITE_P(Thickness, RoughBaseSheet, ::testing::Values(0.5, 1.0, 2.0, 4.0), cells_name);

}  // namespace
}  // namespace runout
