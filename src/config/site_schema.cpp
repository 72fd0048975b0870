// The one declaration of every key of site.toml and of a material file. To add a key: add a
// member to the struct in site_config.hpp (with its default), one entry here, and regenerate
// docs/sites.md (see docs/sites.md, "Regenerating this reference").
#include "config/site_schema.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>

namespace runout::config::schema {
namespace {

const Unit dimensionless{};
const Unit metre{"m", 1.0};
const Unit millimetre{"mm", 1e-3};
const Unit second{"s", 1.0};
const Unit metre_per_s2{"m/s2", 1.0};
const Unit degree{"deg", std::numbers::pi / 180.0};
const Unit kilopascal{"kPa", 1e3};
const Unit megapascal{"MPa", 1e6};
const Unit kg_per_m3{"kg/m3", 1.0};
// A unit weight in kN/m3 is a density of 1000 / g kg/m3 per kN/m3.
const Unit kN_per_m3{"kN/m3", 1e3 / unit_weight_gravity};
const Unit of_height{"fraction of H_ini", 1.0};
const Unit of_width{"fraction of L_ini", 1.0};
const Unit of_tc{"multiple of t_c = sqrt(H_ini/g)", 1.0};
const Unit of_speed{"fraction of sqrt(g H_ini)", 1.0};

// Intervals in the usual notation: closed [a, b], open (a, b) and the half-open ones.
Range closed(double low, double high) { return {Bound{low, true}, Bound{high, true}, {}}; }
Range open(double low, double high) { return {Bound{low, false}, Bound{high, false}, {}}; }
Range open_closed(double low, double high) { return {Bound{low, false}, Bound{high, true}, {}}; }
Range closed_open(double low, double high) { return {Bound{low, true}, Bound{high, false}, {}}; }
Range bounded_by(Range range, std::string key) {
  range.upper_key = std::move(key);
  return range;
}

// `field` is a generic lambda returning a reference to the member, e.g.
// [](auto& s) -> auto& { return s.grid.cell_size; }, so one accessor serves get and set.
template <class Config, class Field>
KeySpec<Config> real(std::string path, Unit unit, Range range, Field field, std::string help) {
  KeySpec<Config> key;
  key.path = std::move(path);
  key.type = ValueType::real;
  key.unit = std::move(unit);
  key.range = std::move(range);
  key.help = std::move(help);
  key.get = [field](const Config& config) -> Value { return field(config); };
  key.set = [field](Config& config, const Value& value) { field(config) = std::get<double>(value); };
  return key;
}

template <class Config, class Field>
KeySpec<Config> integer(std::string path, Range range, Field field, std::string help) {
  KeySpec<Config> key;
  key.path = std::move(path);
  key.type = ValueType::integer;
  key.range = std::move(range);
  key.help = std::move(help);
  key.get = [field](const Config& config) -> Value { return static_cast<std::int64_t>(field(config)); };
  key.set = [field](Config& config, const Value& value) {
    field(config) = static_cast<int>(std::get<std::int64_t>(value));
  };
  return key;
}

template <class Config, class Field>
KeySpec<Config> boolean(std::string path, Field field, std::string help) {
  KeySpec<Config> key;
  key.path = std::move(path);
  key.type = ValueType::boolean;
  key.help = std::move(help);
  key.get = [field](const Config& config) -> Value { return field(config); };
  key.set = [field](Config& config, const Value& value) { field(config) = std::get<bool>(value); };
  return key;
}

template <class Config, class Field>
KeySpec<Config> text(std::string path, Field field, std::string help, std::vector<std::string> choices = {}) {
  KeySpec<Config> key;
  key.path = std::move(path);
  key.type = ValueType::string;
  key.choices = std::move(choices);
  key.help = std::move(help);
  key.get = [field](const Config& config) -> Value { return field(config); };
  key.set = [field](Config& config, const Value& value) { field(config) = std::get<std::string>(value); };
  return key;
}

// An enum chosen by name; `choices` lists the names in the order of the enum's values.
template <class Config, class Enum, class Field>
KeySpec<Config> choice(std::string path, std::vector<std::string> choices, Field field, std::string help) {
  KeySpec<Config> key;
  key.path = std::move(path);
  key.type = ValueType::string;
  key.choices = choices;
  key.help = std::move(help);
  key.get = [field, choices](const Config& config) -> Value {
    return choices.at(static_cast<std::size_t>(field(config)));
  };
  key.set = [field, choices](Config& config, const Value& value) {
    const auto found = std::find(choices.begin(), choices.end(), std::get<std::string>(value));
    field(config) = static_cast<Enum>(found - choices.begin());
  };
  return key;
}

template <class Key>
Key with_presence(Key key, Presence presence, std::string default_note = {}) {
  key.presence = presence;
  key.default_note = std::move(default_note);
  return key;
}

template <class Key>
Key with_alternative(Key key, std::string alternative) {
  key.alternative = std::move(alternative);
  return key;
}

template <class Key>
Key added_later(Key key, Value value_before) {
  key.hash_omitted_at = std::move(value_before);
  return key;
}

// Also left out of the hash where `acts` says the key does nothing.
template <class Key, class Config>
Key added_later(Key key, Value value_before, std::function<bool(const Config&)> acts) {
  key.hash_omitted_at = std::move(value_before);
  key.hash_omitted_when = [acts = std::move(acts)](const Config& config) { return !acts(config); };
  return key;
}

template <class Key>
Key without_get(Key key) {
  key.get = nullptr;
  return key;
}

// A number with no member of its own: the loader's cross-checks turn it into other values.
template <class Config>
KeySpec<Config> unbound(std::string path, Unit unit, Range range, std::string help) {
  KeySpec<Config> key;
  key.path = std::move(path);
  key.type = ValueType::real;
  key.unit = std::move(unit);
  key.range = std::move(range);
  key.help = std::move(help);
  return key;
}

std::vector<SiteKey> make_site_keys() {
  using S = SiteConfig;
  std::vector<SiteKey> keys;
  // [site]
  keys.push_back(with_presence(
      text<S>("site.name", [](auto& s) -> auto& { return s.name; },
              "Name of the site, used in outputs and as the output folder out/NAME when -o is not given: one folder name (not empty, '.' or '..', without '/' or '\\')."),
      Presence::defaulted, "folder name (or file stem)"));
  keys.push_back(with_presence(
      text<S>("site.kind", [](auto& s) -> auto& { return s.kind; },
              "What the site is: a laboratory step (column) collapse.", {"step_collapse"}),
      Presence::required));
  keys.push_back(text<S>("site.description", [](auto& s) -> auto& { return s.description; },
                         "Free text: what the site models."));
  // [step]
  keys.push_back(real<S>("step.height_m", metre, open_closed(0, 1000),
                         [](auto& s) -> auto& { return s.step.height; },
                         "Initial column height H_ini."));
  keys.push_back(with_alternative(real<S>("step.aspect_ratio", dimensionless, open_closed(0, 100),
                                          [](auto& s) -> auto& { return s.step.aspect_ratio; },
                                          "Aspect ratio a = H_ini / L_ini; give this or step.width_m, not both."),
                                  "step.width_m"));
  keys.push_back(with_alternative(
      with_presence(unbound<S>("step.width_m", metre, open_closed(0, 1000),
                               "Initial column width L_ini; sets aspect_ratio = height_m / width_m."),
                    Presence::optional, "- (from aspect_ratio)"),
      "step.aspect_ratio"));
  keys.push_back(real<S>("step.domain_length_m", metre, closed(0, 1e5),
                         [](auto& s) -> auto& { return s.step.domain_length; },
                         "Length of the flat base from the back wall; 0 = automatic (L_ini + 2 height_m). A flow that "
                         "reaches the far end is held there: the run says so (metrics.json reached_domain_end)."));
  keys.push_back(text<S>("step.material", [](auto& s) -> auto& { return s.step.material; },
                         "Material of the column: a name (searched, see above) or a path ending in .toml."));
  // [base]
  keys.push_back(choice<S, BaseModel>("base.model", {"coulomb", "weak_layer"},
                                      [](auto& s) -> auto& { return s.base.model; },
                                      "Basal contact: Coulomb friction on the grid, or C2009's no-slip base "
                                      "under a weakened layer of the material."));
  keys.push_back(real<S>("base.friction_angle_deg", degree, closed(0, 89),
                         [](auto& s) -> auto& { return s.base.friction_angle; },
                         "Basal friction angle phi_b (Coulomb friction, or the weak layer's friction)."));
  keys.push_back(real<S>("base.layer_cohesion_kPa", kilopascal, closed(0, 1e6),
                         [](auto& s) -> auto& { return s.base.layer_cohesion; },
                         "Cohesion of the weak layer (weak_layer only)."));
  keys.push_back(integer<S>("base.layer_cells", closed(1, 4),
                            [](auto& s) -> auto& { return s.base.layer_cells; },
                            "Thickness of the weak layer in cells (weak_layer only)."));
  keys.push_back(added_later(
      real<S>("base.layer_thickness_m", metre, closed(0, 100), [](auto& s) -> auto& { return s.base.layer_thickness; },
              "Thickness of the weak layer in metres (weak_layer only), the same at every cell size; "
              "0 = base.layer_cells cells. More than the height of the lowest points, half a row of points: h / (2 "
              "points_per_cell) on the lattice; with gmsh, H / (2 round(H / s)), s = h / points_per_cell."),
      0.0));
  keys.push_back(added_later(
      choice<S, LayerKind>("base.layer_kind", {"band", "material"}, [](auto& s) -> auto& { return s.base.layer_kind; },
                           "What the weak layer is (weak_layer only): a band above the base that weakens whatever "
                           "material is in it, or the material that lies in that band at release, weak wherever "
                           "it flows while the material arriving later at the base keeps its own strength."),
      std::string("band")));
  keys.push_back(added_later(
      choice<S, FrictionNodes>("base.friction_nodes", {"wall_line", "normal_reaction"},
                               [](auto& s) -> auto& { return s.base.friction_nodes; },
                               "Where Coulomb friction acts (coulomb only): on the base's line of grid nodes, or "
                               "on every node the base's normal reaction reaches, in proportion to it."),
      std::string("wall_line")));
  keys.push_back(added_later(
      choice<S, NoSlipLimit>(
          "base.no_slip_limit", {"layer_strength", "none"}, [](auto& s) -> auto& { return s.base.no_slip_limit; },
          "What limits the weak layer's no-slip base (weak_layer only): the layer's strength (the base's shear "
          "reaction is at most the steady-shear strength of the material on it, c cos(phi) + sigma_n sin(phi) at "
          "psi = 0, so a layer thinner than a cell slips there), or nothing (the lowest node row held at rest "
          "whatever it takes; the model before 2026-12-21)."),
      std::string("none"),
      std::function<bool(const S&)>([](const S& s) { return s.base.model == BaseModel::weak_layer; })));
  keys.push_back(added_later(
      choice<S, FrictionLimit>(
          "base.friction_limit", {"none", "material_strength"}, [](auto& s) -> auto& { return s.base.friction_limit; },
          "What limits the Coulomb base's friction (coulomb only): nothing (tan(phi_b) times the normal reaction), "
          "or also the steady-shear strength of the material on the base, c cos(phi) + sigma_n sin(phi) at psi = 0 "
          "(a base stronger than that holds the material still, and the flow shears in a zone of the material just "
          "above it that a rate-independent material gives no thickness: the slip at that strength stands for it)."),
      std::string("none"),
      std::function<bool(const S&)>([](const S& s) { return s.base.model == BaseModel::coulomb; })));
  // [walls]
  keys.push_back(real<S>("walls.back_friction_angle_deg", degree, closed(0, 89),
                         [](auto& s) -> auto& { return s.walls.back_friction_angle; },
                         "Friction angle of the back wall at x = 0; 0 = free slip."));
  keys.push_back(real<S>("walls.gate_removal_time_s", second, bounded_by(closed(0, 1e6), "solver.end_time_s"),
                         [](auto& s) -> auto& { return s.walls.gate_removal_time; },
                         "Time at which the gate holding the column is removed; the arrest (t_fin, on the run's clock) is sought from then on."));
  // [grid]
  keys.push_back(real<S>("grid.cell_size_m", metre, open_closed(0, 100),
                         [](auto& s) -> auto& { return s.grid.cell_size; },
                         "Edge of the square background cells h; at most the column width and height."));
  keys.push_back(choice<S, ShapeFunction>("grid.shape_function", {"bspline2", "linear"},
                                          [](auto& s) -> auto& { return s.grid.shape; },
                                          "Grid shape functions: quadratic B-splines or linear (tent)."));
  keys.push_back(integer<S>("grid.points_per_cell", closed(1, 6),
                            [](auto& s) -> auto& { return s.grid.points_per_cell; },
                            "Material points per cell edge n (n x n points a cell)."));
  keys.push_back(choice<S, Seeding>("grid.seeding", {"gmsh", "lattice"},
                                    [](auto& s) -> auto& { return s.grid.seeding; },
                                    "Point seeding: gmsh quadrilaterals of size h/n, or a clipped regular lattice."));
  keys.push_back(added_later(
      real<S>("grid.split_spacing_cells", dimensionless, closed(0, 100),
              [](auto& s) -> auto& { return s.grid.split_spacing_cells; },
              "A point splits in two along its stretch where the points around it lie further apart than this "
              "many cells (its share of material, carried by the flow, measured as a reduced lattice basis; "
              "docs/theory.md). 0 = points never split. Otherwise at least 1 / points_per_cell, the spacing at "
              "seeding."),
      0.0));
  // [solver]
  keys.push_back(choice<S, TransferScheme>("solver.scheme", {"usl", "musl"},
                                           [](auto& s) -> auto& { return s.solver.scheme; },
                                           "Explicit step: update stress last, or modified USL."));
  keys.push_back(choice<S, VelocityTransfer>("solver.velocity_transfer", {"apic", "pic"},
                                             [](auto& s) -> auto& { return s.solver.transfer; },
                                             "Grid-to-point velocity transfer: affine PIC or plain PIC."));
  keys.push_back(added_later(
      real<S>("solver.flip_fraction", dimensionless, closed(0, 1),
              [](auto& s) -> auto& { return s.solver.flip_fraction; },
              "Share f of FLIP in the grid-to-point velocity update after release: v_p = sum w v_i(new) + f (v_p - "
              "sum w v_i(old)) (with APIC: Fei et al. 2021). 0 = the transfer alone; towards 1 less dissipative, "
              "noisier, and no longer energy-stable with APIC (docs/theory.md)."),
      0.0));
  keys.push_back(real<S>("solver.cfl", dimensionless, open_closed(0, 1),
                         [](auto& s) -> auto& { return s.solver.cfl; },
                         "Courant number of the automatic time step (p-wave speed plus point speed)."));
  keys.push_back(real<S>("solver.end_time_s", second, open_closed(0, 1e7),
                         [](auto& s) -> auto& { return s.solver.end_time; },
                         "Simulated time at which the run ends (it may stop earlier once all is at rest)."));
  keys.push_back(boolean<S>("solver.fbar", [](auto& s) -> auto& { return s.solver.fbar; },
                            "F-bar averaging of the volume change over each cell (against volumetric locking)."));
  keys.push_back(real<S>("solver.gravity_m_s2", metre_per_s2, open_closed(0, 100),
                         [](auto& s) -> auto& { return s.solver.gravity; },
                         "Acceleration of gravity g."));
  keys.push_back(integer<S>("solver.threads", closed(0, 256),
                            [](auto& s) -> auto& { return s.solver.threads; },
                            "OpenMP threads for the explicit step; 0 = all cores (or OMP_NUM_THREADS). Results do not depend on it."));
  keys.push_back(real<S>("solver.stiffness_scale", dimensionless, closed(1e-6, 1),
                         [](auto& s) -> auto& { return s.solver.stiffness_scale; },
                         "Multiplies every material's elastic moduli (E, hence K and G): below 1 the time step grows as 1/sqrt(scale) at the cost of larger elastic strains (docs/robustness.md measures the error)."));
  keys.push_back(real<S>("solver.debug_time_step_s", second, closed(0, 1e3),
                         [](auto& s) -> auto& { return s.solver.debug_time_step; },
                         "For debugging only: a forced time step after release instead of the automatic CFL step (0 = automatic; the relaxation before release keeps its CFL step). Beyond the CFL limit the run becomes unstable, and the guards stop it."));
  keys.push_back(real<S>("solver.time_step_floor", dimensionless, open(0, 1),
                         [](auto& s) -> auto& { return s.solver.time_step_floor; },
                         "The run stops when the automatic time step falls below this fraction of its value at release (speeds out of bounds)."));
  keys.push_back(real<S>("solver.energy_rise_limit", dimensionless, open(0, 1),
                         [](auto& s) -> auto& { return s.solver.energy_rise_limit; },
                         "The run stops when the material's energy rises above its value at release plus the walls' work by more than this fraction of the total energy at release, potential counted from the grid's lowest corner (energy created: an instability)."));
  // [initial]
  keys.push_back(choice<S, InitialStress>("initial.method", {"k0", "gravity"},
                                          [](auto& s) -> auto& { return s.initial.method; },
                                          "Initial stress: K0 geostatic then relaxation, or gravity applied in increments."));
  keys.push_back(real<S>("initial.relaxation_tolerance", dimensionless, open(0, 1),
                         [](auto& s) -> auto& { return s.initial.relaxation_tolerance; },
                         "Relaxation ends when the out-of-balance force falls below this fraction of the weight."));
  keys.push_back(integer<S>("initial.relaxation_max_steps", closed(0, 1e8),
                            [](auto& s) -> auto& { return s.initial.relaxation_max_steps; },
                            "Most relaxation steps; if the tolerance is not reached by then, the run goes on from that state and says so (stderr, run.log, metrics.json)."));
  keys.push_back(real<S>("initial.damping", dimensionless, closed_open(0, 1),
                         [](auto& s) -> auto& { return s.initial.damping; },
                         "Local (Cundall) damping coefficient, used during relaxation only."));
  // [output]
  keys.push_back(real<S>("output.frame_interval_s", second, open_closed(0, 1e6),
                         [](auto& s) -> auto& { return s.output.frame_interval; },
                         "Simulated time between VTK frames."));
  keys.push_back(real<S>("output.sample_interval_s", second,
                         bounded_by(open_closed(0, 1e6), "output.frame_interval_s"),
                         [](auto& s) -> auto& { return s.output.sample_interval; },
                         "Simulated time between rows of timeseries.csv; at most the frame interval."));
  keys.push_back(boolean<S>("output.vtk", [](auto& s) -> auto& { return s.output.vtk; },
                            "Write VTK frames (points and grid) and run.pvd."));
  keys.push_back(boolean<S>("output.summary_png", [](auto& s) -> auto& { return s.output.summary_png; },
                            "Write the one-figure summary of the run."));
  keys.push_back(real<S>("output.checkpoint_interval_s", second, closed(0, 1e6),
                         [](auto& s) -> auto& { return s.output.checkpoint_interval; },
                         "Simulated time between checkpoints (OUT/checkpoint.h5, for --resume); 0 = only at the end, on Ctrl-C/SIGTERM and when a guard stops the run."));
  // [metrics]
  keys.push_back(real<S>("metrics.front_threshold", of_height, open(0, 1),
                         [](auto& s) -> auto& { return s.metrics.front_threshold; },
                         "The front is the farthest x where the deposit is thicker than this times H_ini."));
  keys.push_back(real<S>("metrics.arrest_advance", of_width, open(0, 1),
                         [](auto& s) -> auto& { return s.metrics.arrest_advance; },
                         "The front has arrested when it advances less than this times L_ini over the window."));
  keys.push_back(real<S>("metrics.arrest_window_tc", of_tc, open_closed(0, 100),
                         [](auto& s) -> auto& { return s.metrics.arrest_window; },
                         "Window over which the front's advance is measured for t_fin."));
  keys.push_back(real<S>("metrics.stop_speed", of_speed, open(0, 1),
                         [](auto& s) -> auto& { return s.metrics.stop_speed; },
                         "The run stops once the largest point speed has stayed below this times sqrt(g H_ini) for stop_window_tc after t_fin."));
  keys.push_back(real<S>("metrics.stop_window_tc", of_tc, open_closed(0, 100),
                         [](auto& s) -> auto& { return s.metrics.stop_window; },
                         "How long after t_fin the largest point speed must stay below stop_speed before the run stops."));
  keys.push_back(real<S>("metrics.flowing_speed", of_speed, open(0, 1),
                         [](auto& s) -> auto& { return s.metrics.flowing_speed; },
                         "Points faster than this times sqrt(g H_ini) count as flowing (static/flowing areas)."));
  return keys;
}

std::vector<MaterialKey> make_material_keys() {
  using M = MaterialConfig;
  std::vector<MaterialKey> keys;
  keys.push_back(choice<M, ConstitutiveKind>("material.model", {"mohr_coulomb", "linear_elastic"},
                                             [](auto& m) -> auto& { return m.model; },
                                             "Constitutive model."));
  keys.push_back(text<M>("material.description", [](auto& m) -> auto& { return m.description; },
                         "Free text: what the material is."));
  keys.push_back(with_presence(text<M>("material.source", [](auto& m) -> auto& { return m.source; },
                                       "Where the values come from: paper and table, or 'assumed' and why."),
                               Presence::required));
  keys.push_back(with_alternative(
      with_presence(real<M>("material.density_kg_m3", kg_per_m3, open_closed(0, 30000),
                            [](auto& m) -> auto& { return m.density; },
                            "Density; give this or unit_weight_kN_m3, not both."),
                    Presence::optional, "one of the two required"),
      "material.unit_weight_kN_m3"));
  keys.push_back(with_alternative(
      with_presence(without_get(real<M>("material.unit_weight_kN_m3", kN_per_m3, open_closed(0, 300),
                                        [](auto& m) -> auto& { return m.density; },
                                        "Unit weight gamma; density = gamma / g with g = 9.81 m/s2.")),
                    Presence::optional, "one of the two required"),
      "material.density_kg_m3"));
  keys.push_back(with_presence(real<M>("material.youngs_modulus_MPa", megapascal, open_closed(0, 1e6),
                                       [](auto& m) -> auto& { return m.youngs_modulus; },
                                       "Young's modulus E (it sets the wave speed and so the time step)."),
                               Presence::required));
  keys.push_back(with_presence(real<M>("material.poisson_ratio", dimensionless, closed_open(0, 0.5),
                                       [](auto& m) -> auto& { return m.poisson_ratio; },
                                       "Poisson's ratio nu."),
                               Presence::required));
  keys.push_back(real<M>("material.cohesion_kPa", kilopascal, closed(0, 1e6),
                         [](auto& m) -> auto& { return m.cohesion; }, "Cohesion c (initial, if softening)."));
  keys.push_back(with_presence(real<M>("material.friction_angle_deg", degree, closed(0, 89),
                                       [](auto& m) -> auto& { return m.friction_angle; },
                                       "Internal friction angle phi (initial, if softening)."),
                               Presence::optional, "required for mohr_coulomb"));
  keys.push_back(real<M>("material.dilatancy_angle_deg", degree,
                         bounded_by(closed(0, 89), "material.friction_angle_deg"),
                         [](auto& m) -> auto& { return m.dilatancy_angle; },
                         "Dilatancy angle psi, at most phi (initial, if softening)."));
  keys.push_back(real<M>("material.tension_cutoff_kPa", kilopascal, closed(0, 1e6),
                         [](auto& m) -> auto& { return m.tension_cutoff; },
                         "Largest tensile principal stress; capped at the apex c / tan(phi)."));
  keys.push_back(real<M>("material.k0", dimensionless, closed(0, 3), [](auto& m) -> auto& { return m.k0; },
                         "At-rest earth pressure coefficient of the initial stress; 0 = 1 - sin(phi)."));
  // [material.softening]: present = softening of phi, c and psi with equivalent plastic strain.
  keys.push_back(with_presence(real<M>("material.softening.residual_friction_angle_deg", degree,
                                       bounded_by(closed(0, 89), "material.friction_angle_deg"),
                                       [](auto& m) -> auto& { return m.residual_friction_angle; },
                                       "Friction angle after softening, at most the initial one."),
                               Presence::optional, "= friction_angle_deg"));
  keys.push_back(with_presence(real<M>("material.softening.residual_cohesion_kPa", kilopascal,
                                       bounded_by(closed(0, 1e6), "material.cohesion_kPa"),
                                       [](auto& m) -> auto& { return m.residual_cohesion; },
                                       "Cohesion after softening, at most the initial one."),
                               Presence::optional, "= cohesion_kPa"));
  keys.push_back(real<M>("material.softening.residual_dilatancy_angle_deg", degree,
                         bounded_by(closed(0, 89), "material.softening.residual_friction_angle_deg"),
                         [](auto& m) -> auto& { return m.residual_dilatancy_angle; },
                         "Dilatancy angle after softening, at most the residual friction angle; 0 when not "
                         "given (the dilation dies out as the material softens to the critical state)."));
  keys.push_back(with_presence(real<M>("material.softening.plastic_strain", dimensionless, open_closed(0, 10),
                                       [](auto& m) -> auto& { return m.softening_plastic_strain; },
                                       "Equivalent plastic strain at which the residual values are reached."),
                               Presence::optional, "required with [material.softening]"));
  keys.push_back(added_later(real<M>("material.softening.reference_cell_size_m", metre, closed(0, 1000),
                                     [](auto& m) -> auto& { return m.softening_reference_cell_size; },
                                     "Cell size h0 at which plastic_strain holds: at cell size h the run uses "
                                     "plastic_strain h0 / h, so that a band one cell wide dissipates the same work "
                                     "at every h (crack band). 0 = plastic_strain at every h, not regularised."),
                             0.0));
  // [material.inertial]: present = the friction angle rises with the inertial number (mu(I)).
  keys.push_back(with_presence(added_later(real<M>("material.inertial.grain_diameter_mm", millimetre, open_closed(0, 1e4),
                                                   [](auto& m) -> auto& { return m.grain_diameter; },
                                                   "Grain diameter d of the inertial number I = gamma_dot d / "
                                                   "sqrt(p / rho) (rho the material's density)."),
                                           0.0),
                               Presence::optional, "required with [material.inertial]"));
  keys.push_back(added_later(real<M>("material.inertial.friction_rise", dimensionless, closed(0, 10),
                                     [](auto& m) -> auto& { return m.friction_rise; },
                                     "mu_2 - mu_s: tan(phi) rises by this times I / (I0 + I) (initial and residual "
                                     "phi alike). 0.26 for glass beads (Jop, Forterre and Pouliquen 2006)."),
                             0.26));
  keys.push_back(added_later(real<M>("material.inertial.reference_inertial_number", dimensionless, open_closed(0, 10),
                                     [](auto& m) -> auto& { return m.reference_inertial_number; },
                                     "I0, the inertial number at which half the rise is reached. 0.279 for glass "
                                     "beads (Jop, Forterre and Pouliquen 2006)."),
                             0.279));
  // [material.nonlocal]: present = the material flows by the nonlocal granular fluidity.
  keys.push_back(with_presence(added_later(real<M>("material.nonlocal.grain_diameter_mm", millimetre, open_closed(0, 1e4),
                                                   [](auto& m) -> auto& { return m.nonlocal_grain_diameter; },
                                                   "Grain diameter d of the nonlocal granular fluidity (Kamrin and "
                                                   "Koval 2012): the cooperativity length xi = A d / sqrt(|mu - "
                                                   "mu_s|) and the local law mu = mu_s + b I, I = gamma_dot d / "
                                                   "sqrt(p / rho), with mu_s = sin(friction_angle). Not with "
                                                   "[material.inertial]."),
                                           0.0),
                               Presence::optional, "required with [material.nonlocal]"));
  keys.push_back(added_later(real<M>("material.nonlocal.amplitude", dimensionless, open_closed(0, 100),
                                     [](auto& m) -> auto& { return m.nonlocal_amplitude; },
                                     "A, the nonlocal amplitude of xi = A d / sqrt(|mu - mu_s|). 0.48 as Kamrin "
                                     "and Koval (2012) fitted it to discrete simulations."),
                             0.48));
  keys.push_back(added_later(real<M>("material.nonlocal.local_slope", dimensionless, open_closed(0, 100),
                                     [](auto& m) -> auto& { return m.local_slope; },
                                     "b, the slope of the local law mu = mu_s + b I. 0.9377 as Kamrin and Koval "
                                     "(2012) fitted it to discrete simulations."),
                             0.9377));
  return keys;
}

template <class Key>
std::vector<std::string> tables_of(const std::vector<Key>& keys) {
  std::vector<std::string> tables;
  for (const auto& key : keys) {
    if (std::find(tables.begin(), tables.end(), key.table()) == tables.end()) tables.push_back(key.table());
  }
  return tables;
}

template <class Key>
const Key* find_key(const std::vector<Key>& keys, const std::string& path) {
  const auto found = std::find_if(keys.begin(), keys.end(), [&](const Key& key) { return key.path == path; });
  return found == keys.end() ? nullptr : &*found;
}

std::string quoted_list(const std::vector<std::string>& words) {
  std::string out;
  for (const auto& word : words) out += (out.empty() ? "\"" : ", \"") + word + "\"";
  return out;
}

std::string format_value(const Value& value, const Unit& unit) {
  if (const auto* number = std::get_if<double>(&value)) return format_number(*number / unit.to_si);
  if (const auto* whole = std::get_if<std::int64_t>(&value)) return std::to_string(*whole);
  if (const auto* flag = std::get_if<bool>(&value)) return *flag ? "true" : "false";
  return "\"" + std::get<std::string>(value) + "\"";
}

// Markdown table cells must not hold a bare '|'.
std::string cell(std::string text) {
  for (std::size_t at = text.find('|'); at != std::string::npos; at = text.find('|', at + 2)) text.replace(at, 1, "\\|");
  return text;
}

template <class Key>
void render_tables(std::ostringstream& out, const std::vector<Key>& keys, const std::vector<std::string>& tables) {
  for (const auto& table : tables) {
    out << "### [" << table << "]\n\n";
    out << "| key | type | default | allowed | unit | meaning |\n";
    out << "|---|---|---|---|---|---|\n";
    for (const auto& key : keys) {
      if (key.table() != table) continue;
      std::string allowed;
      if (!key.choices.empty()) {
        allowed = quoted_list(key.choices);
      } else if (key.type == ValueType::real || key.type == ValueType::integer) {
        allowed = describe_range(key.range);
      } else if (key.type == ValueType::boolean) {
        allowed = "true, false";
      } else {
        allowed = "any text";
      }
      const char* type_name = key.type == ValueType::real      ? "number"
                              : key.type == ValueType::integer ? "integer"
                              : key.type == ValueType::boolean ? "boolean"
                                                               : "string";
      out << "| `" << key.leaf() << "` | " << type_name << " | " << cell(describe_default(key)) << " | "
          << cell(allowed) << " | " << cell(key.unit.name.empty() ? "-" : key.unit.name) << " | "
          << cell(key.help) << " |\n";
    }
    out << "\n";
  }
}

}  // namespace

const std::vector<SiteKey>& site_keys() {
  static const std::vector<SiteKey> keys = make_site_keys();
  return keys;
}

const std::vector<MaterialKey>& material_keys() {
  static const std::vector<MaterialKey> keys = make_material_keys();
  return keys;
}

std::vector<std::string> site_tables() { return tables_of(site_keys()); }
std::vector<std::string> material_tables() { return tables_of(material_keys()); }

const SiteKey* find_site_key(const std::string& path) { return find_key(site_keys(), path); }
const MaterialKey* find_material_key(const std::string& path) { return find_key(material_keys(), path); }

std::string format_number(double value) {
  if (value == 0.0) return "0";
  char buffer[64];
  // Plain digits from 1e-4 to below 1e6, an exponent outside: 0.0125, 20000, 1e7, 1e-5.
  const double magnitude = std::abs(value);
  std::snprintf(buffer, sizeof buffer, magnitude >= 1e6 || magnitude < 1e-4 ? "%.11e" : "%.12g", value);
  std::string text = buffer;
  // 1.00000000000e+06 -> 1e6, 1e-05 -> 1e-5: the way people write exponents.
  const auto exponent = text.find('e');
  if (exponent != std::string::npos) {
    std::string mantissa = text.substr(0, exponent);
    if (mantissa.find('.') != std::string::npos) {
      mantissa.erase(mantissa.find_last_not_of('0') + 1);
      if (mantissa.back() == '.') mantissa.pop_back();
    }
    std::string power = text.substr(exponent + 1);
    const bool negative = power[0] == '-';
    power.erase(0, power.find_first_not_of("+-0"));
    text = mantissa + "e" + (negative ? "-" : "") + power;
  }
  return text;
}

std::size_t character_boundary(const std::string& text, std::size_t longest) {
  if (text.size() <= longest) return text.size();
  std::size_t cut = longest;
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;  // continuation bytes
  return cut;
}

std::string excerpt(const std::string& text, std::size_t longest) {
  const std::size_t cut = character_boundary(text, longest);
  std::string shown;
  for (std::size_t k = 0; k < cut; ++k) {
    const auto byte = static_cast<unsigned char>(text[k]);
    if (byte == '\n') {
      shown += "\\n";
    } else if (byte == '\t') {
      shown += "\\t";
    } else if (byte < 0x20 || byte == 0x7f) {
      char code[8];
      std::snprintf(code, sizeof code, "\\x%02x", byte);
      shown += code;
    } else {
      shown += text[k];
    }
  }
  if (cut < text.size()) shown += "... (" + std::to_string(text.size()) + " bytes)";
  return shown;
}

std::string describe_range(const Range& range) {
  std::string text;
  if (range.lower && range.upper) {
    text = (range.lower->inclusive ? "[" : "(") + format_number(range.lower->value) + ", " +
           format_number(range.upper->value) + (range.upper->inclusive ? "]" : ")");
  } else if (range.lower) {
    text = (range.lower->inclusive ? ">= " : "> ") + format_number(range.lower->value);
  } else if (range.upper) {
    text = (range.upper->inclusive ? "<= " : "< ") + format_number(range.upper->value);
  } else {
    text = "any";
  }
  if (!range.upper_key.empty()) text += ", <= " + range.upper_key;
  return text;
}

std::string describe_type(ValueType type, const Unit& unit, const std::vector<std::string>& choices) {
  switch (type) {
    case ValueType::real:
      return unit.name.empty() ? "a number" : "a number (in " + unit.name + ")";
    case ValueType::integer:
      return "an integer";
    case ValueType::boolean:
      return "true or false";
    case ValueType::string:
      return choices.empty() ? "a string" : "one of " + quoted_list(choices);
  }
  return "a value";
}

template <class Config>
std::string describe_default(const KeySpec<Config>& key) {
  if (!key.default_note.empty()) return key.default_note;
  if (key.presence == Presence::required) return "required";
  if (key.presence == Presence::optional || !key.get) return "-";
  return format_value(key.get(Config{}), key.unit);
}
template std::string describe_default(const KeySpec<SiteConfig>&);
template std::string describe_default(const KeySpec<MaterialConfig>&);

int edit_distance(const std::string& a, const std::string& b) {
  const std::size_t rows = a.size() + 1;
  const std::size_t columns = b.size() + 1;
  std::vector<int> distance(rows * columns);
  auto at = [columns](std::size_t i, std::size_t j) { return i * columns + j; };
  for (std::size_t i = 0; i < rows; ++i) distance[at(i, 0)] = static_cast<int>(i);
  for (std::size_t j = 0; j < columns; ++j) distance[at(0, j)] = static_cast<int>(j);
  for (std::size_t i = 1; i < rows; ++i) {
    for (std::size_t j = 1; j < columns; ++j) {
      const int substitution = a[i - 1] == b[j - 1] ? 0 : 1;
      int best = std::min({distance[at(i - 1, j)] + 1, distance[at(i, j - 1)] + 1,
                           distance[at(i - 1, j - 1)] + substitution});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        best = std::min(best, distance[at(i - 2, j - 2)] + 1);
      }
      distance[at(i, j)] = best;
    }
  }
  return distance[at(rows - 1, columns - 1)];
}

std::vector<std::string> closest_matches(const std::string& word, const std::vector<std::string>& candidates,
                                         std::size_t max_count) {
  auto leaf_of = [](const std::string& path) { return path.substr(path.rfind('.') + 1); };
  const std::string word_leaf = leaf_of(word);
  // A typo is a few edits; allow about a third of the word, at least 2.
  auto tolerance = [](const std::string& text) { return std::max<int>(2, static_cast<int>(text.size()) / 3); };
  std::vector<std::pair<int, std::string>> scored;
  // The distance is at least the difference in length: words far longer than a candidate (a key
  // of a megabyte of garbage) are not compared, which would take time and memory in proportion to
  // the product of the lengths.
  auto distance_within = [](const std::string& a, const std::string& b, int limit) {
    const auto difference = a.size() > b.size() ? a.size() - b.size() : b.size() - a.size();
    return difference > static_cast<std::size_t>(limit) ? limit + 1 : edit_distance(a, b);
  };
  for (const auto& candidate : candidates) {
    int score = distance_within(word, candidate, tolerance(word));
    bool close = score <= tolerance(word);
    // Right key in the wrong table ([step] cell_size_m): the leaf matches closely.
    const int leaf_score = distance_within(word_leaf, leaf_of(candidate), tolerance(word_leaf));
    if (leaf_score <= tolerance(word_leaf) && leaf_of(candidate).size() > 2) {
      close = true;
      score = std::min(score, leaf_score + 1);
    }
    if (close) scored.emplace_back(score, candidate);
  }
  std::stable_sort(scored.begin(), scored.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::string> matches;
  for (const auto& [score, candidate] : scored) {
    if (matches.size() == max_count) break;
    matches.push_back(candidate);
  }
  return matches;
}

}  // namespace runout::config::schema

namespace runout::config {

std::string schema_reference_markdown() {
  std::ostringstream out;
  out << "<!-- Generated from src/config/site_schema.cpp by schema_reference_markdown(); do not edit by hand. -->\n\n";
  out << "## Site file keys (site.toml)\n\n";
  schema::render_tables(out, schema::site_keys(), schema::site_tables());
  out << "## Material file keys (materials/NAME.toml)\n\n";
  schema::render_tables(out, schema::material_keys(), schema::material_tables());
  out << "<!-- End of generated reference. -->\n";
  return out.str();
}

}  // namespace runout::config
