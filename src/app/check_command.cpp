// `runout check`: validates a site and says what a run would do, without running it.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <variant>

#include "app/commands.hpp"
#include "app/errors.hpp"
#include "core/simulation.hpp"
#include "domain/scene.hpp"

namespace runout::app {
namespace {

constexpr double degrees_per_radian = 180.0 / M_PI;

void print_material(const domain::Material& material) {
  std::cout << "  " << material.name << ": density " << material.density << " kg/m3, ";
  if (const auto* mc = std::get_if<MohrCoulomb>(&material.model)) {
    std::cout << "Mohr-Coulomb, E " << mc->youngs_modulus / 1e6 << " MPa, nu " << mc->poisson_ratio << ", c "
              << mc->cohesion / 1e3 << " kPa, phi " << mc->friction_angle * degrees_per_radian << " deg, psi "
              << mc->dilatancy_angle * degrees_per_radian << " deg, tension cut-off " << mc->tension_cutoff / 1e3
              << " kPa";
    if (mc->softening_plastic_strain > 0.0) {
      std::cout << "; softening to c " << mc->residual_cohesion / 1e3 << " kPa, phi "
                << mc->residual_friction_angle * degrees_per_radian << " deg by plastic strain "
                << mc->softening_plastic_strain;
    }
  } else if (const auto* elastic = std::get_if<LinearElastic>(&material.model)) {
    std::cout << "linear elastic, E " << elastic->youngs_modulus / 1e6 << " MPa, nu " << elastic->poisson_ratio;
  }
  std::cout << ", K0 " << material.k0 << "\n";
  if (!material.source.empty()) std::cout << "    source: " << material.source << "\n";
}

int check(const CheckOptions& options) {
  const config::SiteConfig site = config::load_site(options.site, options.overrides);
  const domain::Scene scene = domain::build_scene(site);
  const core::Simulation simulation(scene);
  std::cout << std::setprecision(4);
  std::cout << "site " << site.name << " (" << site.kind << "), " << site.file.string() << ", config hash "
            << site.config_hash << "\n";
  if (!site.description.empty()) std::cout << "  " << site.description << "\n";
  std::cout << "materials:\n";
  for (const auto& material : scene.materials) print_material(material);
  std::cout << "zones:\n";
  for (const auto& zone : scene.zones) {
    std::cout << "  " << zone.name << ": " << scene.materials[zone.material].name << ", " << zone.polygon.vertices.size()
              << " vertices, area " << geometry::area(zone.polygon) << " m2\n";
  }
  std::cout << "physics that will run:\n";
  for (const auto& physics : scene.physics.active) std::cout << "  + " << physics << "\n";
  std::cout << "left out (not needed by this scene):\n";
  for (const auto& [what, why] : scene.physics.left_out) std::cout << "  - " << what << ": " << why << "\n";
  const auto& grid = simulation.grid().geometry;
  const double dt = simulation.time_step_estimate();
  const double end_time = site.solver.end_time;
  const double n_steps = std::ceil(end_time / dt);
  const double point_updates = n_steps * static_cast<double>(simulation.points().size());
  std::cout << "grid: " << grid.n_cells_x << " x " << grid.n_cells_z << " = " << grid.n_cells() << " cells of "
            << grid.cell_size << " m (rounded so that the column is " << std::lround(scene.length_initial / grid.cell_size)
            << " cells wide)\n";
  std::cout << "points: " << simulation.points().size() << " (" << scene.grid.points_per_cell << " x "
            << scene.grid.points_per_cell << " a cell)\n";
  std::cout << "time step: about " << dt << " s at rest (CFL " << site.solver.cfl
            << " on the p-wave speed; it shrinks as the material speeds up)\n";
  // An estimate, not a bound: the step shrinks as the material speeds up, stretched points split,
  // and the relaxation before release takes steps of its own; the run stops early once at rest.
  std::cout << "cost: about " << n_steps << " steps to the end time " << end_time << " s at the step at rest, "
            << point_updates << " point-updates (an estimate: the step shrinks as the material speeds up, "
            << "stretched points split, and the relaxation before release comes on top; the run stops earlier "
            << "once all material has stopped)\n";
  return exit_ok;
}

}  // namespace

int check_site(const CheckOptions& options) {
  return guarded([&] {
    config::reject_repeated_overrides(options.overrides);
    return check(options);
  });
}

}  // namespace runout::app
