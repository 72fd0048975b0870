#pragma once
// Scenes for verification tests, built by hand (no site file): a rectangle of material on a base
// z = 0, between walls on grid lines.
#include <cmath>
#include <limits>
#include <string>

#include "core/simulation.hpp"
#include "domain/scene.hpp"

namespace runout::testing {

inline domain::Material elastic_material(double density, double youngs_modulus, double poisson_ratio) {
  domain::Material material;
  material.name = "elastic";
  material.density = density;
  material.model = LinearElastic{youngs_modulus, poisson_ratio};
  material.k0 = poisson_ratio / (1.0 - poisson_ratio);
  return material;
}

inline domain::Material mohr_coulomb_material(double density, double youngs_modulus, double poisson_ratio,
                                              double cohesion, double friction_angle_deg) {
  domain::Material material;
  material.name = "mohr-coulomb";
  material.density = density;
  const double phi = friction_angle_deg * M_PI / 180.0;
  material.model = make_mohr_coulomb(youngs_modulus, poisson_ratio, cohesion, phi, 0.0,
                                     cohesion > 0.0 ? cohesion / std::tan(phi) : 0.0);
  material.k0 = 1.0 - std::sin(phi);
  return material;
}

// C2009's granular material (phi = 30 deg) as a material file gives it to a step-collapse site:
// rho = 1600 kg/m3, E = 10 MPa, nu = 0.3, c = 1 Pa, tension cut-off 1 Pa.
inline config::MaterialConfig granular_phi30_config() {
  config::MaterialConfig granular;
  granular.name = "granular_phi30";
  granular.density = 1600.0;
  granular.youngs_modulus = 10.0e6;
  granular.poisson_ratio = 0.3;
  granular.cohesion = 1.0;
  granular.friction_angle = 30.0 * M_PI / 180.0;
  granular.tension_cutoff = 1.0;
  return granular;
}

// The a = 3.2 step collapse of C2009 (Table 1 row 12: H_ini = 0.6 m, L_ini = 0.1875 m) with the
// granular material above, in a 1.2 m long domain, as site settings for domain::build_scene.
inline config::SiteConfig step_collapse_site(double cell_size, double end_time) {
  config::SiteConfig site;
  site.name = "step_test";
  site.step.height = 0.6;
  site.step.aspect_ratio = 3.2;
  site.step.domain_length = 1.2;
  site.grid.cell_size = cell_size;
  site.solver.end_time = end_time;
  site.materials = {granular_phi30_config()};
  return site;
}

// A block [x0, x0 + width] x [0, height] of one material in a domain of n_cells_x x n_cells_z cells.
inline domain::Scene block_scene(const domain::Material& material, double cell_size, int n_cells_x, int n_cells_z,
                                 double x0, double width, double height, int points_per_cell = 2) {
  domain::Scene scene;
  scene.materials = {material};
  domain::Zone zone;
  zone.name = "block";
  zone.material = 0;
  zone.polygon.vertices = {{x0, 0.0}, {x0 + width, 0.0}, {x0 + width, height}, {x0, height}};
  scene.zones = {zone};
  scene.grid.cell_size = cell_size;
  scene.grid.n_cells_x = n_cells_x;
  scene.grid.n_cells_z = n_cells_z;
  scene.grid.points_per_cell = points_per_cell;
  scene.grid.seeding = config::Seeding::lattice;
  scene.height_initial = height;
  scene.length_initial = width;
  scene.config.initial.method = config::InitialStress::gravity;
  return scene;
}

inline domain::Wall mirror_wall(const char* name, int axis, double position, int material_side) {
  return {.name = name, .axis = axis, .position = position, .material_side = material_side};
}

inline domain::Wall contact_wall(const char* name, int axis, double position, int material_side, double mu) {
  return {.name = name, .axis = axis, .position = position, .material_side = material_side,
          .kind = domain::WallKind::contact, .friction_coefficient = mu};
}

// The state of the wall of that name (its force, its work), or nullptr.
inline const core::WallState* wall_state(const core::Simulation& simulation, const std::string& name) {
  for (const auto& state : simulation.walls()) {
    if (state.wall.name == name) return &state;
  }
  return nullptr;
}

}  // namespace runout::testing
