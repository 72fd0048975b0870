#include "domain/scene.hpp"

#include <cmath>
#include <iomanip>
#include <numeric>
#include <sstream>

namespace runout::domain {
namespace {

constexpr double infinite_friction = std::numeric_limits<double>::infinity();

// A number rounded to two decimals, without trailing zeros.
std::string two_decimals(double value) {
  std::ostringstream text;
  text << std::round(value * 100.0) / 100.0;
  return text.str();
}

std::string degrees(double radians) { return two_decimals(radians * 180.0 / M_PI) + " deg"; }

// C2009 para. 21: the base is no-slip and the material next to it is weakened to the basal friction
// angle and cohesion, so that it shears there instead of at the wall.
Material weakened_copy(const Material& material, const config::BaseConfig& base) {
  Material weak = material;
  weak.name = material.name + " (weak base layer)";
  if (auto* mc = std::get_if<MohrCoulomb>(&weak.model)) {
    mc->friction_angle = base.friction_angle;
    mc->residual_friction_angle = base.friction_angle;
    mc->cohesion = base.layer_cohesion;
    mc->residual_cohesion = base.layer_cohesion;
    mc->dilatancy_angle = std::min(mc->dilatancy_angle, base.friction_angle);
    mc->residual_dilatancy_angle = std::min(mc->residual_dilatancy_angle, base.friction_angle);
    mc->tension_cutoff = std::min(mc->tension_cutoff, base.layer_cohesion / std::tan(std::max(base.friction_angle, 1e-6)));
    validate(*mc);
  }
  return weak;
}

// What a no-slip base holds the material with, per unit area, before it slips along the base (and
// the most a Coulomb base with base.friction_limit = "material_strength" takes from it): the
// strength of a layer of the material sheared along the base in steady plastic flow, c* + sigma_n
// tan(delta*), c* = c cos(phi) cos(psi) / (1 - sin(phi) sin(psi)) and tan(delta*) = sin(phi)
// cos(psi) / (1 - sin(phi) sin(psi)) (Davis 1968; c + sigma_n tan(phi) at psi = phi), peak values,
// the largest among the materials that can lie on the base. Where the grid cannot resolve that
// layer's shear (a layer thinner than a cell), the slip is its shear band, with its strength
// (docs/theory.md, "Walls and base"). An elastic material has no such bound.
void hold_with_strength(Wall& base, const std::vector<Material>& materials, const std::vector<int>& on_the_base) {
  base.holding_cohesion = 0.0;
  base.holding_tan_friction = 0.0;
  for (const int id : on_the_base) {
    const auto* mc = std::get_if<MohrCoulomb>(&materials[id].model);
    if (mc == nullptr) {
      base.holding_cohesion = std::numeric_limits<double>::infinity();
      return;
    }
    const double sin_phi = std::sin(mc->friction_angle), cos_psi = std::cos(mc->dilatancy_angle);
    const double davis = cos_psi / (1.0 - sin_phi * std::sin(mc->dilatancy_angle));
    base.holding_cohesion = std::max(base.holding_cohesion, mc->cohesion * std::cos(mc->friction_angle) * davis);
    base.holding_tan_friction = std::max(base.holding_tan_friction, sin_phi * davis);
  }
}

Scene build_step_collapse(const config::SiteConfig& site) {
  Scene scene;
  scene.config = site;
  scene.gravity = Vec2(0.0, -site.solver.gravity);
  const auto& step = site.step;
  scene.height_initial = step.height;
  scene.length_initial = step.height / step.aspect_ratio;
  const double width = scene.length_initial;

  // The gate and the back wall lie on grid lines (config::step_cell_size).
  const double h = config::step_cell_size(site);
  const double domain_length = step.domain_length > 0.0 ? step.domain_length : width + 2.0 * step.height;
  // load_site refuses a site file's too short a domain with its line; this guards scenes built
  // from settings in code.
  if (config::step_domain_too_short(site, domain_length)) {
    std::ostringstream bound;
    bound << std::setprecision(6) << config::step_shortest_domain_length(site);
    throw config::ConfigError(site.file, 0, "step.domain_length_m",
                              "must leave at least two cells beyond the column (>= " + bound.str() + " m)");
  }
  scene.grid.origin = Vec2::Zero();
  scene.grid.cell_size = h;
  scene.grid.n_cells_x = static_cast<int>(std::ceil(domain_length / h - 1e-9));
  scene.grid.n_cells_z = static_cast<int>(std::ceil(1.05 * step.height / h)) + 2;
  scene.grid.shape = site.grid.shape;
  scene.grid.points_per_cell = site.grid.points_per_cell;
  scene.grid.split_spacing = site.grid.split_spacing_cells * scene.grid.cell_size;
  scene.grid.seeding = site.grid.seeding;

  for (config::MaterialConfig material_file : site.materials) {
    // The stiffness option: softer elastic moduli, a longer time step (solver.stiffness_scale).
    material_file.youngs_modulus *= site.solver.stiffness_scale;
    scene.materials.push_back(make_material(material_file, h));
  }
  Zone column;
  column.name = "column";
  column.material = 0;
  column.polygon.vertices = {{0.0, 0.0}, {width, 0.0}, {width, step.height}, {0.0, step.height}};
  scene.zones.push_back(column);

  const double length = scene.grid.n_cells_x * h;
  Wall back{.name = "back wall", .axis = 0, .position = 0.0, .material_side = +1};
  if (site.walls.back_friction_angle > 0.0) {
    back.kind = WallKind::contact;
    back.friction_coefficient = std::tan(site.walls.back_friction_angle);
  }
  Wall gate{.name = "gate", .axis = 0, .position = width, .material_side = -1,
            .removal_time = site.walls.gate_removal_time};
  Wall end{.name = "end wall", .axis = 0, .position = length, .material_side = -1};
  Wall base{.name = "base", .axis = 1, .position = 0.0, .material_side = +1, .kind = WallKind::contact};
  if (site.base.model == config::BaseModel::coulomb) {
    base.friction_coefficient = std::tan(site.base.friction_angle);
    base.friction_follows_reaction = site.base.friction_nodes == config::FrictionNodes::normal_reaction;
    if (site.base.friction_limit == config::FrictionLimit::material_strength) {
      std::vector<int> on_the_base(scene.materials.size());
      std::iota(on_the_base.begin(), on_the_base.end(), 0);
      hold_with_strength(base, scene.materials, on_the_base);
    }
  } else {
    base.friction_coefficient = infinite_friction;
    scene.weak_layer.active = true;
    scene.weak_layer.top = site.base.layer_thickness > 0.0 ? site.base.layer_thickness : site.base.layer_cells * h;
    scene.weak_layer.carried = site.base.layer_kind == config::LayerKind::material;
    const int n_materials = static_cast<int>(scene.materials.size());
    for (int id = 0; id < n_materials; ++id) {
      scene.weak_layer.weakened_of.push_back(static_cast<int>(scene.materials.size()));
      scene.materials.push_back(weakened_copy(scene.materials[id], site.base));
    }
    if (site.base.no_slip_limit == config::NoSlipLimit::layer_strength) {
      // A band weakens whatever lies on the base; a carried layer leaves the base beyond it to the
      // materials' own strength.
      std::vector<int> on_the_base = scene.weak_layer.weakened_of;
      if (scene.weak_layer.carried) {
        for (int id = 0; id < n_materials; ++id) on_the_base.push_back(id);
      }
      hold_with_strength(base, scene.materials, on_the_base);
    }
  }
  scene.walls = {back, gate, end, base};
  scene.terrain.points = {{0.0, scene.grid.n_cells_z * h}, {0.0, 0.0}, {length, 0.0},
                          {length, scene.grid.n_cells_z * h}};

  const auto& grid_name = site.grid.shape == config::ShapeFunction::bspline2 ? "quadratic B-spline" : "linear";
  auto& physics = scene.physics;
  if (site.grid.shape == config::ShapeFunction::linear && site.solver.transfer == config::VelocityTransfer::apic) {
    // With linear shape functions the APIC matrix is the velocity gradient, which carries the
    // cell-crossing noise of near-empty nodes back into the momentum: the a = 3.2 step collapse
    // blows up at t ~ 0.2 s (docs/validation.md). PIC with linear functions runs.
    scene.config.solver.transfer = config::VelocityTransfer::pic;
    physics.left_out.emplace_back("APIC transfer", "unstable with linear shape functions; PIC used instead");
  }
  physics.active.push_back(std::string("momentum balance: explicit material point method, ") + grid_name +
                           " shape functions, " + (site.solver.scheme == config::TransferScheme::usl ? "USL" : "MUSL") +
                           ", " + (scene.config.solver.transfer == config::VelocityTransfer::apic ? "APIC" : "PIC") + " transfer" +
                           (site.solver.flip_fraction > 0.0 ? " with FLIP fraction " + two_decimals(site.solver.flip_fraction) : ""));
  const auto& material = scene.materials.front();
  if (const auto* mc = std::get_if<MohrCoulomb>(&material.model)) {
    physics.active.push_back("Mohr-Coulomb elastoplasticity of '" + material.name + "' (phi = " +
                             degrees(mc->friction_angle) + ", psi = " + degrees(mc->dilatancy_angle) +
                             ", tension cut-off)");
    if (mc->softening_plastic_strain > 0.0) {
      const config::MaterialConfig& file = site.materials.front();
      std::ostringstream softening;
      softening << std::setprecision(4) << "strain softening of phi and c, residual at eps_p = "
                << mc->softening_plastic_strain;
      if (file.softening_reference_cell_size > 0.0) {
        softening << " (" << file.softening_plastic_strain << " at h = " << file.softening_reference_cell_size
                  << " m, scaled to h = " << h << " m: crack band)";
      } else {
        softening << " at every cell size (not regularised; material.softening.reference_cell_size_m)";
      }
      physics.active.push_back(softening.str());
    } else {
      physics.left_out.emplace_back("strain softening", "the material has no [material.softening]");
    }
    if (rate_dependent(*mc)) {
      std::ostringstream inertial;
      inertial << std::setprecision(4) << "rate-dependent friction mu(I): tan(phi) + " << mc->inertial.friction_rise
               << " I / (" << mc->inertial.reference_inertial_number << " + I), I = gamma_dot d / sqrt(p / rho), d = "
               << mc->inertial.grain_diameter * 1e3 << " mm";
      physics.active.push_back(inertial.str());
    } else {
      physics.left_out.emplace_back("rate-dependent friction", "the material has no [material.inertial]");
    }
    if (nonlocal(*mc)) {
      std::ostringstream fluidity;
      fluidity << std::setprecision(4) << "nonlocal granular fluidity (Kamrin and Koval 2012): mu = mu_s + "
               << mc->nonlocal.local_slope << " I locally, xi = " << mc->nonlocal.amplitude
               << " d / sqrt(|mu - mu_s|), d = " << mc->nonlocal.grain_diameter * 1e3
               << " mm, mu_s = sin(phi); g solved on the grid every step";
      physics.active.push_back(fluidity.str());
    } else {
      physics.left_out.emplace_back("nonlocal fluidity", "the material has no [material.nonlocal]");
    }
  } else {
    physics.active.push_back("linear elasticity of '" + material.name + "'");
  }
  physics.active.push_back("objective stress update (polar decomposition, C2009 eqs. 6-8)");
  if (site.solver.fbar) physics.active.push_back("F-bar (cell-averaged volume change)");
  if (site.solver.stiffness_scale != 1.0) {
    std::ostringstream scaled;
    scaled << "elastic moduli scaled by " << site.solver.stiffness_scale << " (solver.stiffness_scale)";
    physics.active.push_back(scaled.str());
  }
  physics.active.push_back(site.base.model == config::BaseModel::coulomb
                               ? "Coulomb friction on the base (phi_b = " + degrees(site.base.friction_angle) +
                                     (base.friction_follows_reaction ? ", on the nodes its normal reaction reaches" : "") +
                                     (std::isfinite(base.holding_cohesion)
                                          ? "; at most the strength of the material on it in steady shear, Davis 1968)"
                                          : ")")
                               : "no-slip base with a weakened layer " +
                                     (site.base.layer_thickness > 0.0
                                          ? (std::ostringstream() << site.base.layer_thickness << " m").str()
                                          : std::to_string(site.base.layer_cells) + " cell(s)") +
                                     " thick (phi_b = " + degrees(site.base.friction_angle) + "; " +
                                     (site.base.layer_kind == config::LayerKind::material
                                          ? "the material in it at release, carried with the flow"
                                          : "a band of the grid: whatever material is in it") +
                                     (std::isfinite(base.holding_cohesion)
                                          ? "; held up to the strength of the material on it in steady shear, Davis 1968)"
                                          : "; held at rest whatever it takes)"));
  physics.active.push_back(back.kind == WallKind::mirror ? "free-slip back wall (mirror)" : "Coulomb back wall");
  physics.active.push_back(std::string(site.initial.method == config::InitialStress::k0 ? "K0" : "gravity") +
                           " initial stress, then damped relaxation with the gate closed");
  physics.active.push_back("gate removed at t = " + std::to_string(site.walls.gate_removal_time) + " s");
  physics.left_out.emplace_back("pore pressure", "no water table or saturated zone in the scene");
  physics.left_out.emplace_back("erodible layers", "no erodible zone in the scene");
  physics.left_out.emplace_back("terrain contact", "flat laboratory base on a grid line");
  return scene;
}

Material make_validated_material(const config::MaterialConfig& file, double cell_size) {
  Material material;
  material.name = file.name;
  material.source = file.source;
  material.density = file.density;
  if (file.model == config::ConstitutiveKind::linear_elastic) {
    material.model = LinearElastic{file.youngs_modulus, file.poisson_ratio};
    validate(material.model);
    material.k0 = file.k0 > 0.0 ? file.k0 : file.poisson_ratio / (1.0 - file.poisson_ratio);
    return material;
  }
  MohrCoulomb mc = make_mohr_coulomb(file.youngs_modulus, file.poisson_ratio, file.cohesion, file.friction_angle,
                                     file.dilatancy_angle, file.tension_cutoff);
  if (file.softening) {
    // Regularised by the crack band: the strain that holds at the reference cell size, scaled to
    // this one; without a reference, the file's strain at every cell size.
    const double strain = file.softening_reference_cell_size > 0.0
                              ? scaled_softening_strain(file.softening_plastic_strain,
                                                        file.softening_reference_cell_size, cell_size)
                              : file.softening_plastic_strain;
    mc = with_softening(mc, file.residual_cohesion, file.residual_friction_angle, file.residual_dilatancy_angle,
                        strain);
  }
  // A grain diameter of 0 (no [material.inertial]) leaves the model rate independent (rate_dependent).
  mc = with_inertial_friction(mc, {file.grain_diameter, file.friction_rise, file.reference_inertial_number});
  // Likewise a nonlocal grain diameter of 0 (no [material.nonlocal]): no fluidity (nonlocal).
  mc = with_nonlocal_fluidity(mc, {file.nonlocal_grain_diameter, file.nonlocal_amplitude, file.local_slope});
  material.model = mc;
  // Jaky's at-rest coefficient unless the file gives one.
  material.k0 = file.k0 > 0.0 ? file.k0 : 1.0 - std::sin(file.friction_angle);
  return material;
}

}  // namespace

Material make_material(const config::MaterialConfig& file, double cell_size) {
  try {
    return make_validated_material(file, cell_size);
  } catch (const std::invalid_argument& error) {
    // A combination the constitutive model refuses (e.g. a dilatancy beyond its limit for this nu).
    throw config::ConfigError(file.file, 0, "material", error.what());
  }
}

Scene build_scene(const config::SiteConfig& site) {
  if (site.kind == "step_collapse") return build_step_collapse(site);
  throw config::ConfigError(site.file, 0, "site.kind", "unknown scene kind '" + site.kind + "'");
}

}  // namespace runout::domain
