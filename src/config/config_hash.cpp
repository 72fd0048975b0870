// The configuration hash: outputs name the configuration that made them by a digest of every
// effective value, so that two runs with equal hashes ran the same inputs whatever the comments,
// layout, key order, spelling (width_m or aspect_ratio) or the path of their files' folder. The
// texts site.name (by default the folder's own name), site.description and step.material (as
// written) are values too (docs/sites.md, "The configuration hash").
#include <algorithm>
#include <cstdint>
#include <cstdio>

#include "config/site_config.hpp"
#include "config/site_schema.hpp"

namespace runout::config {
namespace {

// Reals with 12 significant digits: values closer than that are one configuration, and equal
// values reached by different spellings (width_m or aspect_ratio: 0.6 / 0.1875 is 3.2 less one ulp;
// unit weight or density) then hash alike. Any change a user makes shows in 12 digits.
std::string canonical_text(const schema::Value& value) {
  if (const auto* number = std::get_if<double>(&value)) {
    char buffer[40];
    std::snprintf(buffer, sizeof buffer, "%.12g", *number);
    return buffer;
  }
  if (const auto* whole = std::get_if<std::int64_t>(&value)) return std::to_string(*whole);
  if (const auto* flag = std::get_if<bool>(&value)) return *flag ? "true" : "false";
  std::string text = "\"";
  for (const char character : std::get<std::string>(value)) {
    if (character == '"' || character == '\\') text += '\\';
    if (character == '\n') {
      text += "\\n";
      continue;
    }
    text += character;
  }
  return text + "\"";
}

template <class Config>
void dump_keys(const std::vector<schema::KeySpec<Config>>& keys, const Config& config, const std::string& prefix,
               std::vector<std::string>& lines) {
  for (const auto& key : keys) {
    if (!key.get) continue;
    const schema::Value value = key.get(config);
    if (key.hash_omitted_at && canonical_text(value) == canonical_text(*key.hash_omitted_at)) continue;
    if (key.hash_omitted_when && key.hash_omitted_when(config)) continue;
    lines.push_back(prefix + key.path + " = " + canonical_text(value));
  }
}

}  // namespace

namespace schema {

std::uint64_t fnv1a_64(std::string_view text) {
  // Fowler, Noll and Vo: the 64-bit offset basis and prime as published with the algorithm.
  std::uint64_t hash = 14695981039346656037ull;
  for (const unsigned char byte : text) {
    hash ^= byte;
    hash *= 1099511628211ull;
  }
  return hash;
}

}  // namespace schema

std::string canonical_dump(const SiteConfig& site) {
  std::vector<std::string> lines;
  dump_keys(schema::site_keys(), site, "", lines);
  for (std::size_t index = 0; index < site.materials.size(); ++index) {
    const MaterialConfig& material = site.materials[index];
    const std::string prefix = "materials[" + std::to_string(index) + "].";
    lines.push_back(prefix + "name = " + canonical_text(material.name));
    lines.push_back(prefix + "softening = " + canonical_text(material.softening));
    // The material keys are dumped by effective value, so residual values that default to the
    // initial ones and a capped tension cut-off hash as what the solver will use.
    dump_keys(schema::material_keys(), material, prefix, lines);
  }
  std::sort(lines.begin(), lines.end());
  std::string dump;
  for (const auto& line : lines) dump += line + "\n";
  return dump;
}

std::string compute_config_hash(const SiteConfig& site) {
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(schema::fnv1a_64(canonical_dump(site))));
  return hex;
}

}  // namespace runout::config
