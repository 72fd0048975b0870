// Reading site and material files: TOML -> validated structs in SI, every error naming the file,
// the line and the key. The keys, their types, ranges and help come from site_schema.cpp; what is
// here is the order of work and the rules that tie several keys together; toml_file.cpp reads
// each file.
#include <toml.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "config/site_config.hpp"
#include "config/site_schema.hpp"
#include "config/toml_file.hpp"

namespace runout::config {
namespace {

namespace fs = std::filesystem;
using schema::KeySpec;
using schema::Presence;
using schema::Value;
using schema::ValueType;
using schema::excerpt;
using schema::format_number;

// Where the values of --set come from, in messages.
const fs::path override_source{"<--set>"};

// One value as written in a file or on the command line, and where it was written.
struct Entry {
  std::string path;  // dotted key
  toml::value value;
  fs::path file;
  int line = 0;  // 0 for --set
};

// What one file (after its overrides) says: its leaf values and the tables it opens.
struct Document {
  fs::path file;
  std::vector<Entry> entries;
  std::vector<std::pair<std::string, int>> tables;  // table path, line of its header (0 if unknown)

  const Entry* find(const std::string& path) const {
    const auto found = std::find_if(entries.begin(), entries.end(), [&](const Entry& e) { return e.path == path; });
    return found == entries.end() ? nullptr : &*found;
  }
  bool has_table(const std::string& table) const {
    return std::any_of(tables.begin(), tables.end(), [&](const auto& seen) { return seen.first == table; });
  }
  int table_line(const std::string& table) const {
    for (const auto& [name, line] : tables) {
      if (name == table) return line;
    }
    return 0;
  }
};

// ---- small text helpers ----

std::string single_quoted(const std::string& text) { return "'" + text + "'"; }

std::string join(const std::vector<std::string>& words, const std::string& separator,
                 const std::string& open = "'", const std::string& close = "'") {
  std::string out;
  for (const auto& word : words) out += (out.empty() ? "" : separator) + open + word + close;
  return out;
}

// "; did you mean 'grid.cell_size_m'?" or "; close matches: 'a', 'b'" or "".
std::string suggestion(const std::vector<std::string>& matches, const std::string& open = "'",
                       const std::string& close = "'") {
  if (matches.empty()) return {};
  if (matches.size() == 1) return "; did you mean " + open + matches[0] + close + "?";
  return "; close matches: " + join(matches, ", ", open, close);
}

std::string describe_toml(const toml::value& value) {
  if (const auto text = scalar_text(value)) return *text;
  switch (value.type()) {
    case toml::value_t::string:
      return "the string \"" + excerpt(value.as_string().str) + "\"";
    case toml::value_t::array:
      return "an array";
    case toml::value_t::table:
      return "a table";
    default:
      return "a date or time";
  }
}

// Ends a sentence with a full stop unless it ends with one already (or with a question).
std::string end_sentence(const std::string& text) {
  if (!text.empty() && (text.back() == '.' || text.back() == '?')) return text;
  return text + ".";
}

// A problem with a key, closed by the key's unit and help text: "must be > 0 (got -0.01); unit m.
// Edge of the square background cells h; ...".
template <class Key>
std::string about(std::string problem, const Key& key) {
  if (!key.unit.name.empty()) problem += "; unit " + key.unit.name;
  return end_sentence(problem) + " " + key.help;
}

// ---- reading a file into a Document ----

template <class Config>
std::vector<std::string> key_paths(const std::vector<KeySpec<Config>>& keys) {
  std::vector<std::string> paths;
  for (const auto& key : keys) paths.push_back(key.path);
  return paths;
}

template <class Config>
const KeySpec<Config>* find_key(const std::vector<KeySpec<Config>>& keys, const std::string& path) {
  const auto found = std::find_if(keys.begin(), keys.end(), [&](const auto& key) { return key.path == path; });
  return found == keys.end() ? nullptr : &*found;
}

// Walks the TOML tree against the schema: every table must be known, every leaf a known key.
// Children are visited in file order so that the first problem reported is the first in the file.
template <class Config>
void collect(const toml::value& table, const std::string& prefix, const std::vector<KeySpec<Config>>& keys,
             const std::vector<std::string>& tables, const std::string& table_hint, Document& document) {
  std::vector<std::pair<std::string, const toml::value*>> children;
  for (const auto& [name, value] : table.as_table()) children.emplace_back(name, &value);
  std::stable_sort(children.begin(), children.end(), [](const auto& a, const auto& b) {
    return a.second->location().line() < b.second->location().line();
  });
  const std::vector<std::string> paths = key_paths(keys);
  for (const auto& [name, value] : children) {
    const std::string path = prefix.empty() ? name : prefix + "." + name;
    const int line = static_cast<int>(value->location().line());
    const bool known_table = std::find(tables.begin(), tables.end(), path) != tables.end();
    const auto* key = find_key(keys, path);
    if (value->is_table() && known_table) {
      document.tables.emplace_back(path, line);
      collect(*value, path, keys, tables, table_hint, document);
    } else if (key) {
      document.entries.push_back(Entry{path, *value, document.file, line});
    } else if (known_table) {
      throw ConfigError(document.file, line, path,
                        "must be a table: write [" + path + "] on a line of its own, then its keys");
    } else if (value->is_table()) {
      std::string message = "unknown table [" + path + "]";
      message += suggestion(schema::closest_matches(path, tables), "[", "]");
      message = end_sentence(message) + " Tables of this file: " + join(tables, ", ", "[", "]");
      if (path == "material" || path == "materials") message = end_sentence(message) + " " + table_hint;
      throw ConfigError(document.file, line, path, message);
    } else {
      std::string message = "unknown key" + suggestion(schema::closest_matches(path, paths));
      if (!prefix.empty() && schema::closest_matches(path, paths).empty()) {
        std::vector<std::string> siblings;
        for (const auto& candidate : keys) {
          if (candidate.table() == prefix) siblings.push_back(candidate.leaf());
        }
        message += "; keys of [" + prefix + "]: " + join(siblings, ", ");
      }
      throw ConfigError(document.file, line, path, message);
    }
  }
}

template <class Config>
Document read_document(const fs::path& file, const std::vector<KeySpec<Config>>& keys,
                       const std::vector<std::string>& tables, const std::string& table_hint) {
  Document document;
  document.file = file;
  collect(read_toml_file(file), "", keys, tables, table_hint, document);
  return document;
}

// Overrides replace what the file says; giving one spelling of a value (step.width_m) drops the
// file's other spelling (step.aspect_ratio), so that --set works whichever the file used.
template <class Config>
void merge_overrides(Document& document, const std::vector<Entry>& overrides,
                     const std::vector<KeySpec<Config>>& keys) {
  for (const Entry& entry : overrides) {
    const auto* key = find_key(keys, entry.path);
    std::erase_if(document.entries, [&](const Entry& existing) {
      return existing.path == entry.path || (!key->alternative.empty() && existing.path == key->alternative);
    });
    document.entries.push_back(entry);
    if (!document.has_table(key->table())) document.tables.emplace_back(key->table(), 0);
  }
}

// ---- values ----

template <class Key>
void check_range(const Key& key, double number, const Entry& entry) {
  if (!std::isfinite(number)) {
    throw ConfigError(entry.file, entry.line, key.path, about("must be a finite number (got " + describe_toml(entry.value) + ")", key));
  }
  const schema::Range& range = key.range;
  std::string problem;
  if (range.lower && (number < range.lower->value || (!range.lower->inclusive && number == range.lower->value))) {
    problem = std::string("must be ") + (range.lower->inclusive ? ">= " : "> ") + format_number(range.lower->value);
  } else if (range.upper &&
             (number > range.upper->value || (!range.upper->inclusive && number == range.upper->value))) {
    problem = std::string("must be ") + (range.upper->inclusive ? "<= " : "< ") + format_number(range.upper->value);
  }
  if (problem.empty()) return;
  problem += " (got " + format_number(number) + ")";
  if (range.lower && range.upper) {
    schema::Range fixed = range;
    fixed.upper_key.clear();
    problem += "; allowed " + schema::describe_range(fixed);
  }
  throw ConfigError(entry.file, entry.line, key.path, about(problem, key));
}

template <class Key>
Value to_value(const Key& key, const Entry& entry) {
  const toml::value& value = entry.value;
  auto error = [&](const std::string& problem) { return ConfigError(entry.file, entry.line, key.path, about(problem, key)); };
  auto expected = [&](const std::string& extra) {
    return error("expected " + schema::describe_type(key.type, key.unit, key.choices) + ", got " +
                 describe_toml(value) + extra);
  };
  switch (key.type) {
    case ValueType::real: {
      double number = 0.0;
      if (value.is_floating()) {
        number = value.as_floating();
      } else if (value.is_integer()) {
        number = static_cast<double>(value.as_integer());
      } else {
        throw expected(value.is_string() ? hint_for_number_text(value.as_string().str, key.leaf(), key.unit.name) : "");
      }
      check_range(key, number, entry);
      return number * key.unit.to_si;
    }
    case ValueType::integer: {
      std::int64_t whole = 0;
      if (value.is_integer()) {
        whole = value.as_integer();
      } else if (value.is_floating() && std::isfinite(value.as_floating()) &&
                 value.as_floating() == std::round(value.as_floating()) && std::abs(value.as_floating()) < 1e15) {
        whole = static_cast<std::int64_t>(value.as_floating());
      } else if (value.is_floating()) {
        throw error("must be an integer (got " + describe_toml(value) + ")");
      } else {
        throw expected(value.is_string() ? hint_for_number_text(value.as_string().str, key.leaf(), "") : "");
      }
      check_range(key, static_cast<double>(whole), entry);
      return whole;
    }
    case ValueType::boolean: {
      if (value.is_boolean()) return value.as_boolean();
      if (value.is_string() && (value.as_string().str == "true" || value.as_string().str == "false")) {
        throw expected("; remove the quotes: " + key.leaf() + " = " + value.as_string().str);
      }
      throw expected("");
    }
    case ValueType::string: {
      if (!value.is_string()) {
        throw expected(value.is_table() || value.is_array() ? "" : "; text values need double quotes: \"" +
                                                                       describe_toml(value) + "\"");
      }
      const std::string text = value.as_string().str;
      if (!key.choices.empty() && std::find(key.choices.begin(), key.choices.end(), text) == key.choices.end()) {
        throw error("must be one of " + join(key.choices, ", ", "\"", "\"") + " (got \"" + excerpt(text) + "\")" +
                    suggestion(schema::closest_matches(text, key.choices), "\"", "\""));
      }
      return text;
    }
  }
  throw error("has a type the schema does not know");
}

std::string example_value(const schema::ValueType type, const std::vector<std::string>& choices) {
  if (!choices.empty()) return "\"" + choices.front() + "\"";
  switch (type) {
    case ValueType::real:
      return "<number>";
    case ValueType::integer:
      return "<integer>";
    case ValueType::boolean:
      return "true";
    case ValueType::string:
      return "\"...\"";
  }
  return "...";
}

template <class Config>
ConfigError missing(const Document& document, const KeySpec<Config>& key, const std::string& condition = "") {
  std::string message = "missing (required" + condition + "): write " + key.leaf() + " = " +
                        example_value(key.type, key.choices) + " under [" + key.table() + "]";
  if (!key.choices.empty()) message += "; one of " + join(key.choices, ", ", "\"", "\"");
  return ConfigError(document.file, document.table_line(key.table()), key.path, about(message, key));
}

// Converts and range-checks every entry, writes it into the struct, and checks that required keys
// are there and that no value is given in two spellings.
template <class Config>
void apply(const Document& document, const std::vector<KeySpec<Config>>& keys, Config& config) {
  for (const Entry& entry : document.entries) {
    const auto* key = find_key(keys, entry.path);
    const Value value = to_value(*key, entry);
    if (key->set) key->set(config, value);
  }
  for (const auto& key : keys) {
    if (key.presence == Presence::required && !document.find(key.path)) throw missing(document, key);
    if (key.alternative.empty()) continue;
    const Entry* one = document.find(key.path);
    const Entry* other = document.find(key.alternative);
    if (one && other && one->line >= other->line) {
      throw ConfigError(one->file, one->line, one->path,
                        about("give " + key.alternative.substr(key.alternative.rfind('.') + 1) + " or " + key.leaf() +
                                  ", not both (" + other->path + " is on line " + std::to_string(other->line) + ")",
                              key));
    }
  }
}

// Upper bounds given by another key (dilatancy <= friction, sample interval <= frame interval),
// checked on the effective values once defaults are in place.
template <class Config>
void check_bounds_between_keys(const Document& document, const std::vector<KeySpec<Config>>& keys,
                               const Config& config) {
  for (const auto& key : keys) {
    if (key.range.upper_key.empty() || !key.get) continue;
    const auto* bound_key = find_key(keys, key.range.upper_key);
    const double value = std::get<double>(key.get(config));
    const double limit = std::get<double>(bound_key->get(config));
    if (value <= limit) continue;
    const Entry* own = document.find(key.path);
    const Entry* bound = document.find(bound_key->path);
    const Entry* where = own ? own : bound;
    std::string message = "must be <= " + bound_key->path + " = " + format_number(limit / bound_key->unit.to_si);
    message += bound ? (bound->line > 0 ? " (line " + std::to_string(bound->line) + ")" : " (--set)")
                     : std::string(" (its default)");
    message += " (got " + format_number(value / key.unit.to_si) + (own ? ")" : ", the default)");
    throw ConfigError(where ? where->file : document.file, where ? where->line : 0, key.path, about(message, key));
  }
}

// ---- overrides ----

struct Override {
  std::string path;
  std::string text;
};

}  // namespace

std::string override_key(const std::string& override) {
  const auto equals = override.find('=');
  return equals == std::string::npos ? std::string() : trim(override.substr(0, equals));
}

namespace {

Override split_override(const std::string& raw) {
  const std::string key = override_key(raw);
  if (key.empty()) {
    throw ConfigError(override_source, 0, "",
                      "expected key=value (e.g. grid.cell_size_m=0.01 or material.friction_angle_deg=25), got '" +
                          excerpt(raw) + "'");
  }
  return {key, trim(raw.substr(raw.find('=') + 1))};
}

// The text after '=' read as a TOML value (so 0.01, 2, true and "linear" mean what they mean in
// a file); a string key takes the text as it is, quotes optional, so grid.shape_function=linear
// works. Text that is not a TOML value stays text, and the type check explains the problem.
toml::value override_value(const std::string& text, ValueType type) {
  const bool quoted_text = text.size() >= 2 && ((text.front() == '"' && text.back() == '"') ||
                                                (text.front() == '\'' && text.back() == '\''));
  if (type == ValueType::string && !quoted_text) return toml::value(text);
  if (line_of_deep_nesting(text) > 0) return toml::value(text);  // stays text: see toml_file.cpp, deepest_nesting
  try {
    std::istringstream in("value = " + text);
    const toml::value root = toml::parse(in, override_source.string());
    if (root.as_table().size() == 1) return root.at("value");
  } catch (const toml::exception&) {
    // not a TOML value: keep the text
  }
  return toml::value(text);
}

// ---- the site and its materials ----

fs::path find_site_file(const fs::path& site) {
  std::error_code status;
  if (fs::is_directory(site, status)) {
    const fs::path file = site / "site.toml";
    if (!fs::is_regular_file(file, status)) {
      throw ConfigError(site, 0, "",
                        "this folder holds no site.toml (SITE is a folder holding site.toml, or a .toml file)");
    }
    return file;
  }
  if (fs::is_regular_file(site, status)) {
    if (site.extension() != ".toml") {
      throw ConfigError(site, 0, "", "is neither a folder holding site.toml nor a .toml file");
    }
    return site;
  }
  throw ConfigError(site, 0, "", "no such file or folder (SITE is a folder holding site.toml, or a .toml file)");
}

std::string default_site_name(const fs::path& site, const fs::path& file) {
  std::error_code status;
  const fs::path folder = fs::is_directory(site, status) || file.filename() == "site.toml"
                              ? fs::weakly_canonical(file, status).parent_path()
                              : fs::path{};
  if (!folder.empty()) return folder.filename().string();
  return file.stem().string();
}

std::vector<fs::path> split_search_path(const char* variable) {
  std::vector<fs::path> folders;
  if (!variable) return folders;
  std::istringstream in(variable);
  std::string folder;
  while (std::getline(in, folder, ':')) {
    if (!folder.empty()) folders.emplace_back(folder);
  }
  return folders;
}

// step.material: a path (it has a '/' or ends in .toml) relative to the site file's folder, or a
// name looked up in <site folder>/materials, then $RUNOUT_MATERIALS_PATH, then the repository's
// materials/ folder (RUNOUT_MATERIALS_DIR, fixed at build time).
fs::path resolve_material(const std::string& reference, const fs::path& site_folder, const fs::path& site_file,
                          const Entry* where) {
  const fs::path error_file = where ? where->file : site_file;
  const int error_line = where ? where->line : 0;
  const std::string key = "step.material";
  const auto& material_key = *schema::find_site_key(key);
  if (reference.empty()) throw ConfigError(error_file, error_line, key, about("is empty", material_key));
  std::error_code status;
  const bool is_path = reference.find('/') != std::string::npos ||
                       (reference.size() > 5 && reference.ends_with(".toml"));
  if (is_path) {
    const fs::path file = site_folder / reference;
    if (fs::is_regular_file(file, status)) return file;
    throw ConfigError(error_file, error_line, key,
                      "material file not found: looked for " + file.string() +
                          " (a path in step.material is relative to the site file's folder)");
  }
  std::vector<std::pair<fs::path, std::string>> folders = {{site_folder / "materials", "the site's materials/"}};
  for (const auto& folder : split_search_path(std::getenv("RUNOUT_MATERIALS_PATH"))) {
    folders.emplace_back(folder, "RUNOUT_MATERIALS_PATH");
  }
  folders.emplace_back(fs::path(RUNOUT_MATERIALS_DIR), "runout's materials/");
  std::vector<std::string> looked;
  std::vector<std::string> known;
  for (const auto& [folder, why] : folders) {
    const fs::path file = folder / (reference + ".toml");
    if (fs::is_regular_file(file, status)) return file;
    looked.push_back(file.string() + " (" + why + ")");
    if (!fs::is_directory(folder, status)) continue;
    for (const auto& item : fs::directory_iterator(folder, status)) {
      if (item.path().extension() == ".toml") known.push_back(item.path().stem().string());
    }
  }
  if (!std::getenv("RUNOUT_MATERIALS_PATH")) looked.back() += "; RUNOUT_MATERIALS_PATH is not set";
  std::sort(known.begin(), known.end());
  known.erase(std::unique(known.begin(), known.end()), known.end());
  throw ConfigError(error_file, error_line, key,
                    "material " + single_quoted(excerpt(reference)) + " not found; looked for " + join(looked, ", ", "", "") +
                        suggestion(schema::closest_matches(reference, known)));
}

MaterialConfig load_material(const fs::path& file, const std::vector<Entry>& overrides) {
  const auto& keys = schema::material_keys();
  Document document = read_document(file, keys, schema::material_tables(), "");
  merge_overrides(document, overrides, keys);
  MaterialConfig material;
  material.name = file.stem().string();
  material.file = file;
  apply(document, keys, material);

  if (!document.find("material.density_kg_m3") && !document.find("material.unit_weight_kN_m3")) {
    throw ConfigError(file, document.table_line("material"), "material.density_kg_m3",
                      "missing: give density_kg_m3 (kg/m3) or unit_weight_kN_m3 (kN/m3), exactly one");
  }
  const bool mohr_coulomb = material.model == ConstitutiveKind::mohr_coulomb;
  if (mohr_coulomb && !document.find("material.friction_angle_deg")) {
    throw missing(document, *schema::find_material_key("material.friction_angle_deg"), " for model \"mohr_coulomb\"");
  }
  // An optional table of a Mohr-Coulomb material: whether it is present; an error where the
  // material is linear elastic (`elastic_has_none` says why) or the table lacks its required key.
  const auto mohr_coulomb_table = [&](const std::string& table, const std::string& required_key,
                                      const std::string& elastic_has_none) {
    const bool present = document.has_table(table);
    if (present && !mohr_coulomb) {
      throw ConfigError(file, document.table_line(table), table, elastic_has_none);
    }
    if (present && !document.find(table + "." + required_key)) {
      throw missing(document, *schema::find_material_key(table + "." + required_key),
                    " when [" + table + "] is present");
    }
    return present;
  };
  material.softening = mohr_coulomb_table(
      "material.softening", "plastic_strain",
      "softening needs model = \"mohr_coulomb\" (a linear elastic material does not yield)");
  const bool inertial = mohr_coulomb_table(
      "material.inertial", "grain_diameter_mm",
      "a rate-dependent friction needs model = \"mohr_coulomb\" (a linear elastic material has none)");
  // Checked before its grain diameter: a material given both rate dependences hears of that first.
  if (document.has_table("material.nonlocal") && inertial) {
    throw ConfigError(file, document.table_line("material.nonlocal"), "material.nonlocal",
                      "give [material.nonlocal] or [material.inertial], not both: the nonlocal fluidity has its own "
                      "rate dependence (mu = mu_s + b I)");
  }
  mohr_coulomb_table("material.nonlocal", "grain_diameter_mm",
                     "the nonlocal fluidity needs model = \"mohr_coulomb\" (a linear elastic material does not flow)");
  // Residual values not given are the initial ones: that parameter does not soften. Without the
  // table nothing softens, and the residual values equal the initial ones.
  if (!material.softening || !document.find("material.softening.residual_friction_angle_deg")) {
    material.residual_friction_angle = material.friction_angle;
  }
  if (!material.softening || !document.find("material.softening.residual_cohesion_kPa")) {
    material.residual_cohesion = material.cohesion;
  }
  if (!material.softening) material.residual_dilatancy_angle = material.dilatancy_angle;
  if (mohr_coulomb) {
    check_bounds_between_keys(document, keys, material);
    // Beyond the apex c / tan(phi) of the Mohr-Coulomb cone a tension cut-off cuts nothing.
    if (material.friction_angle > 0.0) {
      material.tension_cutoff = std::min(material.tension_cutoff, material.cohesion / std::tan(material.friction_angle));
    }
  }
  return material;
}

// A size as a person reads it: 3 significant digits (4.24e8), "more than 1e308" for infinity.
std::string magnitude(double value) {
  if (!std::isfinite(value)) return "more than 1e308";
  if (value == 0.0) return "0";
  const double unit = std::pow(10.0, std::floor(std::log10(std::abs(value))) - 2.0);
  return format_number(std::round(value / unit) * unit);
}

// The largest problem a site may describe. Beyond it a run would take days on a workstation (a
// few million point-updates a second, docs/performance.md) and `runout check`, which lays out the
// grid and seeds the points, would allocate gigabytes (about 60 bytes a grid node, 250 a point) or
// overflow the grid's int indices (a cell size of 1e-320 m).
constexpr double most_grid_cells = 4e6;
constexpr double most_points = 1e6;

// The grid and points the scene would have, estimated as domain::build_scene lays them out (cell
// size rounded so that the column is a whole number of cells wide; automatic base length L_ini +
// 2 H_ini; 5 % headroom above the column and 2 cells more), in doubles so that absurd values
// cannot overflow anything.
void check_problem_size(const Document& document, const SiteConfig& site, const Entry* cell) {
  const double width = site.step.width();
  const double cells_across = step_cells_across(site);
  const double h = step_cell_size(site);
  const double base_length = site.step.domain_length > 0.0 ? site.step.domain_length : width + 2.0 * site.step.height;
  const double grid_cells = std::ceil(base_length / h) * (std::ceil(1.05 * site.step.height / h) + 2.0);
  const double per_cell = static_cast<double>(site.grid.points_per_cell) * site.grid.points_per_cell;
  const double points = cells_across * std::ceil(site.step.height / h) * per_cell;
  if (grid_cells <= most_grid_cells && points <= most_points) return;
  const Entry* where = cell;
  for (const char* path : {"step.domain_length_m", "step.width_m", "step.aspect_ratio", "step.height_m"}) {
    if (!where) where = document.find(path);
  }
  const auto& cell_key = *schema::find_site_key("grid.cell_size_m");
  auto count = [](double number) { return std::isfinite(number) ? "about " + magnitude(number) : magnitude(number); };
  const std::string problem =
      grid_cells > most_grid_cells
          ? "gives a grid of " + count(grid_cells) + " cells (" + count(std::ceil(base_length / h)) +
                " along the base), more than the " + format_number(most_grid_cells) + " runout takes"
          : "gives " + count(points) + " material points in the column (" + count(cells_across) +
                " cells across, " + std::to_string(site.grid.points_per_cell) + " x " +
                std::to_string(site.grid.points_per_cell) + " points a cell), more than the " +
                format_number(most_points) + " runout takes";
  throw ConfigError(where ? where->file : document.file, where ? where->line : 0, cell_key.path,
                    about(problem + " (cell size " + format_number(site.grid.cell_size) + " m" +
                              (cell ? "" : ", the default") + "); choose a larger cell size",
                          cell_key));
}

// site.name names the run's output folder (out/NAME when -o is not given): it must be one folder
// name, not a path that would put the run elsewhere ("/tmp/x", "../x") or straight into out/ ("").
void check_site_name(const Document& document, const SiteConfig& site) {
  const Entry* where = document.find("site.name");
  if (!where) return;  // the folder's or the file's own name
  const std::string& name = site.name;
  const bool one_folder = !name.empty() && name != "." && name != ".." &&
                          name.find_first_of(std::string("/\\\0", 3)) == std::string::npos;
  if (!one_folder) {
    throw ConfigError(where->file, where->line, "site.name",
                      "\"" + schema::excerpt(name) + "\" is not allowed: it names the output folder (out/NAME), so it must be " +
                          "one folder name, not empty, '.', '..' or holding '/' or '\\'");
  }
}

void check_step_collapse(const Document& document, SiteConfig& site) {
  const Entry* width = document.find("step.width_m");
  if (width) {
    const auto& width_key = *schema::find_site_key("step.width_m");
    const double width_m = std::get<double>(to_value(width_key, *width));
    site.step.aspect_ratio = site.step.height / width_m;
    const auto& aspect_key = *schema::find_site_key("step.aspect_ratio");
    if (site.step.aspect_ratio > aspect_key.range.upper->value) {
      throw ConfigError(width->file, width->line, width->path,
                        about("gives aspect_ratio = height_m / width_m = " + format_number(site.step.aspect_ratio) +
                                  ", beyond the allowed " + schema::describe_range(aspect_key.range),
                              width_key));
    }
  } else {
    // The other way round: the width the aspect ratio gives must be one step.width_m allows (an
    // aspect ratio of 1e-320 would make the column infinitely wide).
    const auto& width_key = *schema::find_site_key("step.width_m");
    if (site.step.width() > width_key.range.upper->value) {
      const Entry* aspect = document.find("step.aspect_ratio");
      const Entry* where = aspect ? aspect : document.find("step.height_m");
      throw ConfigError(where ? where->file : document.file, where ? where->line : 0, "step.aspect_ratio",
                        about("gives L_ini = height_m / aspect_ratio of " + magnitude(site.step.width()) +
                                  " m, beyond the allowed width " + schema::describe_range(width_key.range) + " m",
                              *schema::find_site_key("step.aspect_ratio")));
    }
  }
  const auto& cell_key = *schema::find_site_key("grid.cell_size_m");
  const Entry* cell = document.find(cell_key.path);
  const double cell_size = site.grid.cell_size;
  const double column_width = site.step.width();
  auto cell_error = [&](const std::string& problem) {
    const Entry* where = cell ? cell : (width ? width : document.find("step.aspect_ratio"));
    if (!where) where = document.find("step.height_m");
    return ConfigError(where ? where->file : document.file, where ? where->line : 0, cell_key.path,
                       about(problem + " (got " + format_number(cell_size) + (cell ? "" : ", the default") +
                                 "), so that the column spans whole cells",
                             cell_key));
  };
  if (cell_size > column_width) {
    throw cell_error("must be <= the column width L_ini = height_m / aspect_ratio = " + format_number(column_width) + " m");
  }
  if (cell_size > site.step.height) {
    throw cell_error("must be <= the column height height_m = " + format_number(site.step.height) + " m");
  }
  // The scene rounds the cell size so that the column is a whole number of cells wide; the
  // rounded size must fit the height too.
  // (With the slack of a rounding: 0.27 / round(0.27 / 0.09) is 0.09 and one ulp.)
  if (const double rounded = step_cell_size(site); rounded > site.step.height * (1.0 + 1e-12)) {
    throw cell_error("rounded to make the column a whole number of cells wide, L_ini / round(L_ini / cell_size_m) = " +
                     format_number(rounded) + " m, must be <= the column height height_m = " +
                     format_number(site.step.height) + " m");
  }
  check_problem_size(document, site, cell);
  // C2009's weak layer is the material with the base's friction and cohesion: it needs one of the
  // two, as any Mohr-Coulomb material does (material::validate refuses c = phi = 0).
  if (site.base.model == BaseModel::weak_layer && site.base.friction_angle == 0.0 && site.base.layer_cohesion == 0.0) {
    const Entry* where = document.find("base.layer_cohesion_kPa");
    for (const char* path : {"base.friction_angle_deg", "base.model"}) {
      if (!where) where = document.find(path);
    }
    throw ConfigError(where ? where->file : document.file, where ? where->line : 0, "base.layer_cohesion_kPa",
                      about("and base.friction_angle_deg are both 0: the weak layer would have no strength; give "
                            "it a friction angle or a cohesion",
                            *schema::find_site_key("base.layer_cohesion_kPa")));
  }
  // The lowest points lie half a row above the base (step_lowest_points_height), and the layer holds
  // the points strictly below its top: one no thicker (within the rounding of where gmsh puts them)
  // would hold none and weaken nothing.
  if (site.base.model == BaseModel::weak_layer && site.base.layer_thickness > 0.0) {
    const double lowest_points = step_lowest_points_height(site);
    if (site.base.layer_thickness <= lowest_points * (1.0 + 1e-9)) {
      const Entry* where = document.find("base.layer_thickness_m");
      throw ConfigError(where ? where->file : document.file, where ? where->line : 0, "base.layer_thickness_m",
                        about("must exceed the height of the lowest points above the base, half a row of "
                              "points = " + format_number(lowest_points) +
                                  " m (got " + format_number(site.base.layer_thickness) +
                                  "), or the layer holds no point; or set 0 and use base.layer_cells",
                              *schema::find_site_key("base.layer_thickness_m")));
    }
  }
  // A limit below the spacing at seeding would split every point at the first step, and its halves
  // again, until they lie closer than the limit: a finer seeding asked for in the wrong key.
  if (site.grid.split_spacing_cells > 0.0 && site.grid.split_spacing_cells * site.grid.points_per_cell < 1.0) {
    const Entry* where = document.find("grid.split_spacing_cells");
    throw ConfigError(where ? where->file : document.file, where ? where->line : 0, "grid.split_spacing_cells",
                      about("must be 0 (points never split) or at least 1 / points_per_cell = " +
                                format_number(1.0 / site.grid.points_per_cell) + ", the spacing at seeding (got " +
                                format_number(site.grid.split_spacing_cells) +
                                "); for more points from the start raise grid.points_per_cell",
                            *schema::find_site_key("grid.split_spacing_cells")));
  }
  // At least two cells beyond the column (h as the scene rounds it), as the scene needs.
  if (site.step.domain_length > 0.0 && step_domain_too_short(site, site.step.domain_length)) {
    const Entry* domain = document.find("step.domain_length_m");
    throw ConfigError(domain->file, domain->line, domain->path,
                      about("must leave at least two cells beyond the column, L_ini + 2 h = " +
                                format_number(column_width) + " + 2 x " + format_number(step_cell_size(site)) +
                                " = " + format_number(step_shortest_domain_length(site)) + " m (got " +
                                format_number(site.step.domain_length) + "), or be 0 (automatic)",
                            *schema::find_site_key(domain->path)));
  }
}

// The constitutive models a step collapse can run (the solver's registry may know more).
bool step_collapse_supports(ConstitutiveKind model) {
  return model == ConstitutiveKind::mohr_coulomb || model == ConstitutiveKind::linear_elastic;
}

}  // namespace

std::string other_spelling(const std::string& key) {
  if (const auto* site_key = schema::find_site_key(key)) return site_key->alternative;
  if (const auto* material_key = schema::find_material_key(key)) return material_key->alternative;
  return {};
}

std::vector<std::string> laid_over(const std::vector<std::string>& base, const std::vector<std::string>& over) {
  std::vector<std::string> replaced;
  for (const auto& raw : over) {
    const std::string key = override_key(raw);
    replaced.push_back(key);
    if (const std::string other = other_spelling(key); !other.empty()) replaced.push_back(other);
  }
  std::vector<std::string> laid;
  for (const auto& raw : base) {
    if (std::find(replaced.begin(), replaced.end(), override_key(raw)) == replaced.end()) laid.push_back(raw);
  }
  laid.insert(laid.end(), over.begin(), over.end());
  return laid;
}

void reject_repeated_overrides(const std::vector<std::string>& overrides) {
  struct Given {
    std::string path;
    std::string raw;
  };
  std::vector<Given> given;
  for (const auto& raw : overrides) {
    const Override override = split_override(raw);
    const auto* site_key = schema::find_site_key(override.path);
    const auto* material_key = schema::find_material_key(override.path);
    if (!site_key && !material_key) continue;  // load_site names it, with the closest keys
    const std::string& alternative = site_key ? site_key->alternative : material_key->alternative;
    for (const Given& earlier : given) {
      if (earlier.path == override.path) {
        throw ConfigError(override_source, 0, override.path,
                          "given twice (--set " + earlier.raw + ", then --set " + raw + "): give each key once");
      }
      if (!alternative.empty() && earlier.path == alternative) {
        throw ConfigError(override_source, 0, override.path,
                          "given with its other spelling " + alternative + " (--set " + earlier.raw + ", then --set " +
                              raw + "), which sets the same value: give one of the two");
      }
    }
    given.push_back({override.path, raw});
  }
}

SiteConfig load_site(const std::filesystem::path& site, const std::vector<std::string>& overrides) {
  // Overrides are checked first: a typo in --set is reported whatever the files say.
  std::vector<Entry> site_overrides;
  std::vector<Entry> material_overrides;
  for (const auto& raw : overrides) {
    const Override override = split_override(raw);
    const auto* site_key = schema::find_site_key(override.path);
    const auto* material_key = schema::find_material_key(override.path);
    if (!site_key && !material_key) {
      // A table's name (--set grid=0.01): say so, with the keys it holds.
      std::vector<std::string> candidates = key_paths(schema::site_keys());
      for (const auto& path : key_paths(schema::material_keys())) candidates.push_back(path);
      std::string in_table;  // the keys directly under override.path, when it names a table
      for (const auto& path : candidates) {
        if (path.rfind(override.path + ".", 0) == 0 && path.find('.', override.path.size() + 1) == std::string::npos) {
          in_table += (in_table.empty() ? "" : ", ") + path;
        }
      }
      if (!in_table.empty()) {
        throw ConfigError(override_source, 0, override.path,
                          "is a table, not a key: --set takes one of its keys, KEY=VALUE (" + in_table + ")");
      }
      const std::vector<std::string> matches = schema::closest_matches(override.path, candidates);
      std::string message = "unknown key" + suggestion(matches);
      const bool material_match = std::any_of(matches.begin(), matches.end(), [](const std::string& match) {
        return match.rfind("material.", 0) == 0;
      });
      if (override.path.rfind("material.", 0) != 0 && (matches.empty() || material_match)) {
        message += " (keys of the step's material take the prefix material., e.g. material.friction_angle_deg=25)";
      }
      throw ConfigError(override_source, 0, override.path, message);
    }
    const ValueType type = site_key ? site_key->type : material_key->type;
    Entry entry{override.path, override_value(override.text, type), override_source, 0};
    (site_key ? site_overrides : material_overrides).push_back(std::move(entry));
  }

  const fs::path file = find_site_file(site);
  const auto& keys = schema::site_keys();
  Document document = read_document(
      file, keys, schema::site_tables(),
      "Material parameters live in a material file named by step.material (see docs/sites.md).");
  merge_overrides(document, site_overrides, keys);

  SiteConfig config;
  config.file = file;
  config.name = default_site_name(site, file);
  config.overrides = overrides;
  apply(document, keys, config);
  check_bounds_between_keys(document, keys, config);
  check_site_name(document, config);
  if (config.kind == "step_collapse") check_step_collapse(document, config);

  const fs::path site_folder = file.parent_path();  // empty for a file in the working folder
  const fs::path material_file = resolve_material(config.step.material, site_folder, file, document.find("step.material"));
  config.materials.push_back(load_material(material_file, material_overrides));
  if (!step_collapse_supports(config.materials.front().model)) {
    const Entry* where = document.find("step.material");
    throw ConfigError(where ? where->file : file, where ? where->line : 0, "step.material",
                      "material " + single_quoted(config.materials.front().name) +
                          " has a constitutive model a step collapse cannot run");
  }
  config.config_hash = compute_config_hash(config);
  return config;
}

}  // namespace runout::config
