#pragma once
// The key schema of site and material files: every key is declared once (site_schema.cpp) with
// its dotted path, type, default, allowed range or choices, unit and help text. The loader
// (load_site.cpp) parses and validates by it, error messages quote it, the configuration hash
// walks it and schema_reference_markdown() renders docs/sites.md from it.
//
// Internal to config (and its tests): no TOML types appear here.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "config/site_config.hpp"

namespace runout::config::schema {

enum class ValueType { real, integer, boolean, string };

// A value as the schema sees it: reals in SI (after the unit's factor), the rest as written.
using Value = std::variant<double, std::int64_t, bool, std::string>;

// The unit a key is written in. `to_si` multiplies the number in the file into the SI value the
// structs hold (kPa -> Pa: 1e3; deg -> rad: pi / 180). Dimensionless keys have an empty name.
struct Unit {
  std::string name;
  double to_si = 1.0;
};

struct Bound {
  double value = 0.0;  // in the key's file unit
  bool inclusive = true;
};

// Allowed values of a number: fixed bounds, and optionally an upper bound given by another key of
// the same file (dilatancy <= friction, residual <= initial, sample interval <= frame interval).
struct Range {
  std::optional<Bound> lower;
  std::optional<Bound> upper;
  std::string upper_key;  // dotted path of the key whose value bounds this one (inclusive)
};

enum class Presence {
  defaulted,  // absent: the value of the default-constructed struct
  required,   // absent: error
  optional,   // absent: nothing (the loader's cross-checks decide what absence means)
};

template <class Config>
struct KeySpec {
  std::string path;  // dotted, as written in the file: "grid.cell_size_m"
  ValueType type = ValueType::real;
  Unit unit;
  Range range;
  std::vector<std::string> choices;  // for strings: the allowed values (empty = any text)
  Presence presence = Presence::defaulted;
  std::string default_note;  // docs text when the default is not a plain value
  std::string help;          // one line
  std::string alternative;   // a key giving the same value another way (step.width_m): at most one of the two
  // Reads the effective value (SI) from the struct; empty for keys that are another spelling of a
  // value read through a different key (unit_weight_kN_m3 is density_kg_m3 in other units).
  std::function<Value(const Config&)> get;
  // Writes the value (SI) into the struct; empty for keys the cross-checks apply (step.width_m).
  std::function<void(Config&, const Value&)> set;
  // A key added after outputs were first hashed: at this value, the behaviour from before the key
  // existed, it is left out of the configuration hash, so that finished runs and study cases of
  // earlier versions keep their hash (and a study keeps them) when they did not use it.
  std::optional<Value> hash_omitted_at;
  // A key added later that acts only in some configurations (base.no_slip_limit, under the weak
  // layer): left out of the hash where this says it does not act, so those configurations keep it.
  std::function<bool(const Config&)> hash_omitted_when;

  std::string table() const { return path.substr(0, path.rfind('.')); }
  std::string leaf() const { return path.substr(path.rfind('.') + 1); }
};

using SiteKey = KeySpec<SiteConfig>;
using MaterialKey = KeySpec<MaterialConfig>;

// Keys of site.toml, in the order the docs list them.
const std::vector<SiteKey>& site_keys();
// Keys of a material file, all under [material] (and [material.softening]).
const std::vector<MaterialKey>& material_keys();

// Tables a file of each kind may hold, in docs order: {"site", "step", ...}.
std::vector<std::string> site_tables();
std::vector<std::string> material_tables();

const SiteKey* find_site_key(const std::string& path);
const MaterialKey* find_material_key(const std::string& path);

// Gravity used to turn a unit weight into a density (kN/m3 -> kg/m3), fixed so that a material
// file means the same density whatever the site's solver.gravity_m_s2.
inline constexpr double unit_weight_gravity = 9.81;

// FNV-1a, 64 bit, of the bytes of `text` (the digest behind config_hash).
std::uint64_t fnv1a_64(std::string_view text);

// ---- text helpers shared by the loader, the docs and the hash ----

// A number as a person writes it: 12 significant digits, no trailing zeros, 1e-05 -> 1e-5.
std::string format_number(double value);
// Where to cut `text` to at most `longest` bytes without splitting a UTF-8 character.
std::size_t character_boundary(const std::string& text, std::size_t longest);
// Text quoted back in a message: cut to `longest` bytes (on a UTF-8 character boundary) followed
// by "... (N bytes)", since a value or a key may be a megabyte of garbage, and with control
// characters written as \n, \t, \x1b, ... so that a message is one line and cannot drive the
// terminal.
std::string excerpt(const std::string& text, std::size_t longest = 80);
// "must be > 0", "[0, 89]", "(0, 1e6]": the range in the key's file unit.
std::string describe_range(const Range& range);
// "a number (m)", "an integer", "true or false", "one of \"usl\", \"musl\"", "text".
std::string describe_type(ValueType type, const Unit& unit, const std::vector<std::string>& choices);
// The default as written in a file ("0.0125", "\"bspline2\"", "true"), "required" or "-".
template <class Config>
std::string describe_default(const KeySpec<Config>& key);

// Optimal string alignment distance (Levenshtein with adjacent transpositions).
int edit_distance(const std::string& a, const std::string& b);
// Up to max_count candidates close to `word`, closest first; a dotted word also matches
// candidates whose last component is close (cel_size_m -> grid.cell_size_m).
std::vector<std::string> closest_matches(const std::string& word, const std::vector<std::string>& candidates,
                                         std::size_t max_count = 3);

}  // namespace runout::config::schema
