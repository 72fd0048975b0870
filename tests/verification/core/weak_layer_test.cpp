// C2009's base model, no-slip under a weakened layer, in its two readings (base.layer_kind):
// - band: the layer is a band of the grid, so whatever material is below its top follows the
//   weakened law, the material that flows down into it included;
// - material: the layer is the material that lay in the band at release, weak wherever it flows,
//   and material reaching the base later keeps its own law.
// Checked on the a = 3.2 step at a coarse size (6 cells across the column, lattice seeding):
// the layer at release is the lowest cell's two rows of points, 2 x 12 = 24 points, counted here
// from the lattice, not from the code; at t = 0.3 s (the collapse well under way) the band holds
// exactly the points below its top, more than at release (the flow has come down onto the base
// beyond the column's foot), while the carried layer is still those 24 points, and the column
// material now on the base beside them keeps its own law.
#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

#include "core/simulation.hpp"
#include "domain/scene.hpp"
#include "verification/core/lab_scene.hpp"

namespace runout {
namespace {

constexpr double cell = 0.1875 / 6.0;  // L_ini / 6: the column is 6 cells wide

config::SiteConfig weak_layer_site(config::LayerKind kind) {
  config::SiteConfig site = testing::step_collapse_site(cell, 0.3);
  site.grid.seeding = config::Seeding::lattice;
  site.base.model = config::BaseModel::weak_layer;
  site.base.friction_angle = 10.0 * M_PI / 180.0;
  site.base.layer_kind = kind;
  return site;
}

struct LayerCount {
  std::set<std::int64_t> weak_ids;  // the points following the weakened law, by number (the arrays
                                    // are reordered; a split point's second half has a new number)
  double weak_mass = 0.0;           // ... their mass, kg/m (a split point's halves share its mass)
  int weak_above_top = 0;           // ... of them now above the band's top
  int own_below_top = 0;            // points below the top that keep their own law
  int weak_from_above = 0;          // ... weak points that lay above the top at release
};

LayerCount count_layer(const core::Simulation& simulation) {
  const auto& points = simulation.points();
  const double top = simulation.scene().weak_layer.top;
  LayerCount count;
  for (std::size_t p = 0; p < points.size(); ++p) {
    const bool weak = simulation.active_material(p) != points.material[p];
    const bool below = points.x[p].y() < top;
    if (weak) {
      count.weak_ids.insert(points.id[p]);
      count.weak_mass += points.mass[p];
      count.weak_from_above += points.x_start[p].y() >= top;
    }
    count.weak_above_top += weak && !below;
    count.own_below_top += !weak && below;
  }
  return count;
}

TEST(WeakLayer, BandWeakensWhateverIsInItAndCarriedLayerKeepsItsMaterial) {
  for (const auto kind : {config::LayerKind::band, config::LayerKind::material}) {
    SCOPED_TRACE(kind == config::LayerKind::band ? "band" : "material");
    const domain::Scene scene = domain::build_scene(weak_layer_site(kind));
    ASSERT_NEAR(scene.weak_layer.top, cell, 1e-12);  // one cell; 1e-12 m is the rounding of the grid's sums
    core::Simulation simulation(scene);
    simulation.form_initial_state();
    // At release both are the lowest cell's points: 2 rows of 2 x 6 lattice points.
    const LayerCount at_release = count_layer(simulation);
    EXPECT_EQ(at_release.weak_ids.size(), 24u);
    EXPECT_EQ(at_release.weak_above_top + at_release.own_below_top, 0);
    while (simulation.time() < 0.3) simulation.step();
    const LayerCount later = count_layer(simulation);
    if (kind == config::LayerKind::band) {
      EXPECT_EQ(later.weak_above_top + later.own_below_top, 0);
      EXPECT_GT(later.weak_from_above, 0);  // the spreading flow has brought more material down to the base
    } else {
      // The layer's material, whole, and nothing else: its points (or their halves where they
      // split; halving a mass is exact, their sum is rounded in another order: 1e-14).
      EXPECT_EQ(later.weak_from_above, 0);
      EXPECT_NEAR(later.weak_mass, at_release.weak_mass, 1e-14 * at_release.weak_mass);
      for (const auto id : at_release.weak_ids) EXPECT_EQ(later.weak_ids.count(id), 1u) << "point " << id;
      EXPECT_GT(later.own_below_top, 0);
    }
  }
}

// What the no-slip base holds the material with (docs/theory.md, "Walls and base"): the steady-shear
// strength of Davis (1968), c cos(phi) + sigma_n sin(phi) at psi = 0, of the materials that can lie
// on the base: the band's weakened copy alone (phi_b = 10 deg, c = 1 Pa), or with a carried layer
// the column's own material too (phi = 30 deg, c = 1 Pa), the larger of each term. With
// base.no_slip_limit = "none" it holds whatever it takes.
TEST(WeakLayer, BaseHoldsWithTheSteadyShearStrengthOfWhatCanLieOnIt) {
  const auto base_of = [](const domain::Scene& scene) {
    for (const auto& wall : scene.walls) {
      if (wall.name == std::string("base")) return wall;
    }
    throw std::runtime_error("no base");
  };
  const double phi_b = 10.0 * M_PI / 180.0, phi = 30.0 * M_PI / 180.0, c = 1.0;
  const domain::Wall band = base_of(domain::build_scene(weak_layer_site(config::LayerKind::band)));
  EXPECT_NEAR(band.holding_cohesion, c * std::cos(phi_b), 1e-12);  // exact but for the sines' rounding
  EXPECT_NEAR(band.holding_tan_friction, std::sin(phi_b), 1e-12);
  const domain::Wall carried = base_of(domain::build_scene(weak_layer_site(config::LayerKind::material)));
  EXPECT_NEAR(carried.holding_cohesion, c * std::cos(phi_b), 1e-12);  // cos(10) > cos(30)
  EXPECT_NEAR(carried.holding_tan_friction, std::sin(phi), 1e-12);
  config::SiteConfig site = weak_layer_site(config::LayerKind::band);
  site.base.no_slip_limit = config::NoSlipLimit::none;
  EXPECT_TRUE(std::isinf(base_of(domain::build_scene(site)).holding_cohesion));
}

}  // namespace
}  // namespace runout
