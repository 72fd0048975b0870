// Softening regularised by the crack band (docs/theory.md, "Softening"): a softening band localises
// in about one cell, so the work it dissipates per unit area, about tau eps_ref h, stays the same at
// every cell size h when the strain at which the residual strength is reached scales as 1 / h:
// eps_ref(h) = eps_ref0 h0 / h, with eps_ref0 the material file's plastic_strain and h0 its
// reference_cell_size_m. Without a reference cell size the file's strain holds at every h.
#include <gtest/gtest.h>

#include <string>
#include <variant>

#include "domain/scene.hpp"
#include "verification/core/lab_scene.hpp"

namespace runout {
namespace {

config::SiteConfig softening_site(double cell_size, double reference_cell_size) {
  config::SiteConfig site = testing::step_collapse_site(cell_size, 1.0);
  config::MaterialConfig& material = site.materials.front();
  material.softening = true;
  material.residual_friction_angle = 25.0 * M_PI / 180.0;
  material.residual_cohesion = material.cohesion;
  material.residual_dilatancy_angle = 0.0;
  material.softening_plastic_strain = 0.1;
  material.softening_reference_cell_size = reference_cell_size;
  return site;
}

double softening_strain_of(const domain::Scene& scene) {
  return std::get<MohrCoulomb>(scene.materials.front().model).softening_plastic_strain;
}

bool physics_says(const domain::Scene& scene, const std::string& text) {
  for (const std::string& line : scene.physics.active) {
    if (line.find(text) != std::string::npos) return true;
  }
  return false;
}

TEST(SofteningScale, TheStrainToResidualScalesInverselyWithTheCellSize) {
  // h = 0.0125 and 0.00625 m divide L_ini = 0.1875 m into 15 and 30 cells: the scene keeps them.
  const double reference = 0.01;  // neither cell size, so that every pass tests the scaling
  for (const double h : {0.0125, 0.00625}) {
    SCOPED_TRACE(h);
    const domain::Scene scene = domain::build_scene(softening_site(h, reference));
    ASSERT_NEAR(scene.grid.cell_size, h, 1e-15);
    // One product and one quotient: rounding only.
    EXPECT_NEAR(softening_strain_of(scene), 0.1 * reference / h, 1e-15);
    EXPECT_TRUE(physics_says(scene, "scaled to h = ")) << scene.physics.active.front();
  }
}

TEST(SofteningScale, WithoutAReferenceCellSizeTheFilesStrainHoldsAtEveryCellSize) {
  for (const double h : {0.0125, 0.00625}) {
    SCOPED_TRACE(h);
    const domain::Scene scene = domain::build_scene(softening_site(h, 0.0));
    EXPECT_EQ(softening_strain_of(scene), 0.1);
    EXPECT_TRUE(physics_says(scene, "not regularised"));
  }
}

}  // namespace
}  // namespace runout
