// The crack band (Bazant and Oh 1983; docs/theory.md, "Softening"): unconfined plane-strain
// compression of a block 0.05 m wide and 0.1 m tall of a cohesion-softening Mohr-Coulomb material
// (c 20 -> 2 kPa, phi = 20 deg, psi = 0, E = 10 MPa, nu = 0.3, no gravity) between rough platens
// (contact walls, mu = 1e9), the top one pressed down at 0.02 m/s (reached over 5 ms; the p-wave,
// 92 m/s, crosses the block about 75 times before the force has fallen halfway). Past the peak the
// strain localises in a band about one cell wide, so the shortening the softening takes is about
// the band's slip, eps_ref x its width: with the same eps_ref at every cell size it halves as h halves, and with eps_ref scaled as
// 1 / h (the scene's material.softening.reference_cell_size_m) it does not.
//
// Measured (2026-12-21), h = 5 and 2.5 mm, the shortening from the peak to the force's halfway
// point between the peak and a tenth of it: 1.024 and 0.516 mm with eps_ref = 0.2 at both sizes
// (ratio 0.50); 1.024 and 1.231 mm with eps_ref = 0.2 x 5 mm / h (ratio 1.20). The peak force is
// 2837, 2827 and 2854 N/m.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/simulation.hpp"
#include "verification/core/lab_scene.hpp"

namespace runout {
namespace {

constexpr double width = 0.05, height = 0.1;
constexpr double cohesion = 20e3, residual_cohesion = 2e3;  // Pa
const double phi = 20.0 * M_PI / 180.0;

struct Curve {
  double peak = 0.0;            // N/m, the largest force on the top platen
  double softening_shortening = 0.0;  // m, from the peak to the force's halfway point
};

Curve compress(double h, double softening_strain) {
  domain::Material material;
  material.name = "softening";
  material.density = 1600.0;
  material.model = with_softening(make_mohr_coulomb(1.0e7, 0.3, cohesion, phi, 0.0, cohesion / std::tan(phi)),
                                  residual_cohesion, phi, 0.0, softening_strain);
  material.k0 = 0.5;
  auto scene = testing::block_scene(material, h, static_cast<int>(std::lround(0.15 / h)),
                                    static_cast<int>(std::lround(0.12 / h)), 0.05, width, height);
  scene.gravity = Vec2::Zero();
  // No gravity: the energy at release, the guard's scale, is 0; the platen's work is the input.
  scene.config.solver.energy_rise_limit = std::numeric_limits<double>::infinity();
  scene.walls = {testing::contact_wall("base", 1, 0.0, +1, 1e9), testing::contact_wall("top", 1, height, -1, 1e9)};
  core::Simulation simulation(scene);
  simulation.form_initial_state();
  const core::WallState* top = testing::wall_state(simulation, "top");
  EXPECT_NE(top, nullptr);
  if (top == nullptr) return {};
  const double speed = 0.02, ramp = 0.005, end = 0.15;
  Curve curve;
  double shortening = 0.0, at_peak = 0.0;
  while (simulation.time() < end) {
    const double v = speed * std::min(1.0, simulation.time() / ramp);
    simulation.wall("top").normal_velocity = v;
    shortening += v * simulation.step();
    const double force = top->normal_force;
    if (force > curve.peak) {
      curve.peak = force;
      at_peak = shortening;
    }
    if (curve.peak > 0.0 && force < 0.55 * curve.peak) {
      curve.softening_shortening = shortening - at_peak;
      break;
    }
  }
  return curve;
}

TEST(CrackBand, ScalingTheSofteningStrainWithTheCellSizeKeepsThePostPeakResponse) {
  const double coarse = 0.005, fine = 0.0025, reference_strain = 0.2;
  const Curve same_coarse = compress(coarse, reference_strain);
  const Curve same_fine = compress(fine, reference_strain);
  const Curve scaled_fine = compress(fine, scaled_softening_strain(reference_strain, coarse, fine));
  for (const Curve* curve : {&same_coarse, &same_fine, &scaled_fine}) {
    ASSERT_GT(curve->softening_shortening, 0.0) << "the force never fell to its halfway point";
    // Peak: the plane-strain unconfined strength q_u = 2 c cos(phi) / (1 - sin(phi)) = 57.1 kPa over
    // the width. 3 %: the rough platens confine the block's ends a little (raising it), the band
    // starts before the whole block is at yield (lowering it); measured -0.1 to -1.0 %.
    const double strength = 2.0 * cohesion * std::cos(phi) / (1.0 - std::sin(phi)) * width;
    EXPECT_NEAR(curve->peak, strength, 0.03 * strength);
  }
  const double unscaled_ratio = same_fine.softening_shortening / same_coarse.softening_shortening;
  const double scaled_ratio = scaled_fine.softening_shortening / same_coarse.softening_shortening;
  RecordProperty("unscaled_ratio", std::to_string(unscaled_ratio));
  RecordProperty("scaled_ratio", std::to_string(scaled_ratio));
  // The measure is the band's slip less the block's elastic recovery as the force falls (about
  // 0.23 mm, the same at both sizes). Without the scaling the slip halves with h: the test localises
  // in a band of cells (0.50 measured). 0.7 leaves room for a band wider in cells on the finer grid.
  EXPECT_LT(unscaled_ratio, 0.7);
  // With it the slip stays: the premise, a band of one cell, holds to the band's width in cells,
  // which quadratic B-splines spread over about two and which the finer grid resolves a little
  // wider (a band 1.2 times as wide in cells gives both 0.50 and 1.20), so a factor 4/3 either way;
  // 1.20 measured, far from the unscaled 0.5.
  EXPECT_GT(scaled_ratio, 0.75);
  EXPECT_LT(scaled_ratio, 4.0 / 3.0);
}

}  // namespace
}  // namespace runout
