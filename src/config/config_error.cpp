#include "config/site_config.hpp"
#include "config/site_schema.hpp"

namespace runout::config {
namespace {

// "sites/x/site.toml:12: key 'grid.cell_size_m': must be > 0 ..." -- the file:line: prefix that
// editors and terminals turn into a link; the line is left out when unknown (0), the key when the
// file itself is at fault.
std::string compose(const std::filesystem::path& file, int line, const std::string& key, const std::string& message) {
  std::string text = file.string();
  if (line > 0) text.append(":").append(std::to_string(line));
  text.append(": ");
  // A key of garbage (a megabyte long) is quoted short; key() keeps it whole.
  if (!key.empty()) text.append("key '").append(schema::excerpt(key, 200)).append("': ");
  return text.append(message);
}

}  // namespace

ConfigError::ConfigError(std::filesystem::path file, int line, std::string key, const std::string& message)
    : std::runtime_error(compose(file, line, key, message)),
      file_(std::move(file)),
      line_(line),
      key_(std::move(key)),
      message_(message) {}

}  // namespace runout::config
