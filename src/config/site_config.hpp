#pragma once
// The site and material files, parsed, validated and converted to SI (metres, seconds, kg, Pa,
// radians). config knows nothing of the solver: these are plain values. docs/sites.md lists every
// key with its default, range, unit and help text; the declarations in site_schema.cpp are the
// single source of those facts.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace runout::config {

// Bad input: names the file, the line (0 when unknown), the dotted key (empty when the file
// itself is at fault) and what is allowed.
class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::filesystem::path file, int line, std::string key, const std::string& message);
  const std::filesystem::path& file() const { return file_; }
  int line() const { return line_; }
  const std::string& key() const { return key_; }
  const std::string& message() const { return message_; }

 private:
  std::filesystem::path file_;
  int line_;
  std::string key_;
  std::string message_;
};

enum class ConstitutiveKind { mohr_coulomb, linear_elastic };

struct MaterialConfig {
  std::string name;                 // file stem, e.g. "granular_phi30"
  std::filesystem::path file;       // where it was read from
  std::string description;
  std::string source;               // paper and table the values come from
  ConstitutiveKind model = ConstitutiveKind::mohr_coulomb;
  double density = 0.0;             // kg/m3 (from density_kg_m3 or unit_weight_kN_m3 / g)
  double youngs_modulus = 0.0;      // Pa
  double poisson_ratio = 0.0;
  double cohesion = 0.0;            // Pa
  double friction_angle = 0.0;      // rad
  double dilatancy_angle = 0.0;     // rad
  double tension_cutoff = 0.0;      // Pa, >= 0; at most the apex c / tan(phi) (load_site caps it)
  bool softening = false;           // [material.softening] present
  // Residual values: equal to the initial ones where they do not soften (always, without softening).
  double residual_cohesion = 0.0;   // Pa
  double residual_friction_angle = 0.0;   // rad
  double residual_dilatancy_angle = 0.0;  // rad
  double softening_plastic_strain = 0.0;  // equivalent plastic strain at which residual is reached
  // Cell size at which softening_plastic_strain holds, m; at cell size h the run uses
  // softening_plastic_strain x this / h (crack band). 0 = the same strain at every h.
  double softening_reference_cell_size = 0.0;
  double grain_diameter = 0.0;      // m; > 0 exactly when [material.inertial] is present (phi rises with I)
  double friction_rise = 0.26;      // mu_2 - mu_s
  double reference_inertial_number = 0.279;  // I0
  // [material.nonlocal]: the nonlocal granular fluidity (Kamrin and Koval 2012).
  double nonlocal_grain_diameter = 0.0;  // m; > 0 exactly when [material.nonlocal] is present
  double nonlocal_amplitude = 0.48;      // A
  double local_slope = 0.9377;           // b
  double k0 = 0.0;                  // at-rest earth pressure coefficient; 0 = 1 - sin(phi)
};

enum class BaseModel { coulomb, weak_layer };
// The weak layer: a band of the grid, weakening whatever material is in it (the first model), or
// the material that lay in that band at release, weak wherever it flows (docs/theory.md, "Walls and base").
enum class LayerKind { band, material };
// Where the Coulomb base puts its friction: on the base's line of nodes, or on every node its normal
// reaction reaches, in proportion (docs/theory.md, "Walls and base").
enum class FrictionNodes { wall_line, normal_reaction };
// What limits the weak layer's no-slip base: the layer's strength (the base's shear reaction is at
// most the steady-shear strength of the material on it, c cos(phi) + sigma_n sin(phi) at psi = 0,
// so a layer thinner than a cell slips there at that strength), or nothing (the lowest node row is
// held at rest whatever the reaction, the model before 2026-12-21; docs/theory.md, "Walls and base").
enum class NoSlipLimit { layer_strength, none };
// What limits the Coulomb base's friction: nothing (tan(phi_b) times the normal reaction), or also
// the steady-shear strength of the material on the base (Davis 1968, c cos(phi) + sigma_n sin(phi)
// at psi = 0): a base stronger than that holds the material still and the flow shears in a zone of
// the material just above it, which a rate-independent material gives no thickness of its own, so
// the slip at that strength stands for it at every cell size (docs/theory.md, "Walls and base").
enum class FrictionLimit { none, material_strength };
enum class ShapeFunction { bspline2, linear };
enum class Seeding { gmsh, lattice };
enum class TransferScheme { usl, musl };
enum class VelocityTransfer { apic, pic };
enum class InitialStress { k0, gravity };

struct StepConfig {
  double height = 0.6;              // H_ini, m
  double aspect_ratio = 3.2;        // a = H_ini / L_ini (width = height / aspect_ratio)
  double domain_length = 0.0;       // m; 0 = automatic
  std::string material = "granular_phi30";  // name or path as written (resolved in materials)

  double width() const { return height / aspect_ratio; }  // L_ini, m
};

struct BaseConfig {
  BaseModel model = BaseModel::coulomb;
  double friction_angle = 30.0 * 3.14159265358979323846 / 180.0;  // rad
  double layer_cohesion = 1.0;      // Pa, weak_layer only
  int layer_cells = 1;              // weak layer thickness in cells
  double layer_thickness = 0.0;     // m, weak layer thickness; 0 = layer_cells cells
  LayerKind layer_kind = LayerKind::band;
  FrictionNodes friction_nodes = FrictionNodes::wall_line;  // coulomb only
  FrictionLimit friction_limit = FrictionLimit::none;       // coulomb only
  NoSlipLimit no_slip_limit = NoSlipLimit::layer_strength;  // weak_layer only
};

struct WallsConfig {
  double back_friction_angle = 0.0; // rad; 0 = free slip (mirror)
  double gate_removal_time = 0.0;   // s
};

struct GridConfig {
  double cell_size = 0.0125;        // m (target: rounded so that L_ini is a whole number of cells)
  ShapeFunction shape = ShapeFunction::bspline2;
  int points_per_cell = 2;          // n, so n x n points a cell
  Seeding seeding = Seeding::gmsh;
  double split_spacing_cells = 1.0; // a point splits where its neighbours lie further apart (cells); 0 = never
};

struct SolverConfig {
  TransferScheme scheme = TransferScheme::usl;
  VelocityTransfer transfer = VelocityTransfer::apic;
  double flip_fraction = 0.0;       // share of FLIP in the grid-to-point velocity update (0 = none)
  double cfl = 0.3;
  double end_time = 2.0;            // s
  bool fbar = true;
  double gravity = 9.81;            // m/s2
  int threads = 0;                  // 0 = OpenMP default
  double stiffness_scale = 1.0;     // elastic moduli of every material multiplied by this
  double debug_time_step = 0.0;     // s; 0 = automatic (CFL). A forced step, for debugging only
  double time_step_floor = 1e-3;    // the run stops when the step falls below this times its first value
  double energy_rise_limit = 0.01;  // the run stops when energy is created beyond this share of the energy at release
};

struct InitialConfig {
  InitialStress method = InitialStress::k0;
  double relaxation_tolerance = 1e-3;  // out-of-balance force / weight
  int relaxation_max_steps = 20000;
  double damping = 0.7;             // local (Cundall) damping coefficient, relaxation only
};

struct OutputConfig {
  double frame_interval = 0.05;     // s
  double sample_interval = 0.0025;  // s
  bool vtk = true;
  bool summary_png = true;
  double checkpoint_interval = 0.25;  // s of simulated time between checkpoints; 0 = only at the end
};

struct MetricsConfig {
  double front_threshold = 0.01;    // fraction of H_ini
  double arrest_advance = 0.001;    // fraction of L_ini
  double arrest_window = 0.05;      // multiple of t_c
  double stop_speed = 0.01;         // fraction of sqrt(g H_ini)
  double stop_window = 0.25;        // multiple of t_c
  double flowing_speed = 0.01;      // fraction of sqrt(g H_ini)
};

struct SiteConfig {
  std::filesystem::path file;       // the site.toml read
  std::string name;
  std::string kind = "step_collapse";
  std::string description;
  std::string config_hash;          // hex digest of the effective configuration
  StepConfig step;
  BaseConfig base;
  WallsConfig walls;
  GridConfig grid;
  SolverConfig solver;
  InitialConfig initial;
  OutputConfig output;
  MetricsConfig metrics;
  std::vector<MaterialConfig> materials;  // every material the site references, [0] = step's
  std::vector<std::string> overrides;     // the "--set" strings applied, as given
};

// The step collapse's grid as the scene lays it out (ARCHITECTURE.md, "Base and walls"): the gate
// and the back wall lie on grid lines, so the cell size is rounded to make the column a whole
// number of cells wide. In doubles, so that the loader's checks of absurd values overflow nothing.
inline double step_cells_across(const SiteConfig& site) {
  return std::max(1.0, std::round(site.step.width() / site.grid.cell_size));
}
inline double step_cell_size(const SiteConfig& site) { return site.step.width() / step_cells_across(site); }

// The shortest domain the scene lays out: the column and two cells beyond it. A length is too short
// below it by more than a rounding, so that the digits a user types pass (0.2 + 2 * 0.05 is
// 0.30000000000000004, and 0.3 must pass).
inline double step_shortest_domain_length(const SiteConfig& site) { return site.step.width() + 2.0 * step_cell_size(site); }
inline bool step_domain_too_short(const SiteConfig& site, double length) {
  return length < step_shortest_domain_length(site) * (1.0 - 1e-12);
}

// The height above the base of the lowest points of the column as the seeding lays them, half a
// row (geometry/seeding.cpp): the lattice's rows are the spacing s = h / points_per_cell apart;
// gmsh's even mesh of the column divides its height into round(H / s) rows, taller than s where
// H / s rounds down.
inline double step_lowest_points_height(const SiteConfig& site) {
  const double spacing = step_cell_size(site) / site.grid.points_per_cell;
  if (site.grid.seeding == Seeding::lattice) return 0.5 * spacing;
  return 0.5 * site.step.height / std::max(1.0, std::round(site.step.height / spacing));
}

// Reads SITE (a folder holding site.toml, or a .toml file) and the material files it names,
// applies "--set key=value" overrides (dotted paths, e.g. "step.height_m=1.0" or
// "material.friction_angle_deg=25" for the step's material), validates everything.
// Throws ConfigError.
SiteConfig load_site(const std::filesystem::path& site, const std::vector<std::string>& overrides = {});

// The overrides a user typed (runout run, check and study's --set) name each key once, in one of
// its spellings: a key given twice, or in both spellings (step.width_m and step.aspect_ratio), is
// a ConfigError naming both. load_site itself lets a later override replace an earlier one, which
// a study uses to lay the command line's --set over each case's.
void reject_repeated_overrides(const std::vector<std::string>& overrides);

// The key of "KEY=VALUE", without the blanks around it ("" when there is no '=').
std::string override_key(const std::string& override);

// The key's other spelling (step.width_m <-> step.aspect_ratio, material.density_kg_m3 <->
// material.unit_weight_kN_m3), "" when it has none or is not a key.
std::string other_spelling(const std::string& key);

// `over` laid over `base` ("KEY=VALUE" each): base's settings of a key that `over` sets, in either
// spelling, are left out, then `over` follows. How a study's command-line --set replaces each case's
// own value of a key (runout study --set, docs/sites.md).
std::vector<std::string> laid_over(const std::vector<std::string>& base, const std::vector<std::string>& over);

// Every effective value of the site and its materials, one "key = value" line each, keys sorted,
// reals in SI with 12 significant digits, file paths left out: what config_hash digests, and what
// an output may store to say exactly which configuration made it.
std::string canonical_dump(const SiteConfig& site);

// FNV-1a 64 of canonical_dump(site), 16 lower-case hex digits. load_site stores it in
// SiteConfig::config_hash; call again after changing a loaded SiteConfig in code.
std::string compute_config_hash(const SiteConfig& site);

// The key reference of docs/sites.md (Markdown tables for the site and material files), rendered
// from the schema that parses them.
std::string schema_reference_markdown();

}  // namespace runout::config
