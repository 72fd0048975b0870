#pragma once
// Internal to config (includes toml.hpp; never include it from another module): one TOML file
// read with the limits and messages of the site files (size, nesting, syntax errors with lines).
#include <toml.hpp>

#include <filesystem>

namespace runout::config {

// Throws ConfigError naming the file (and the line of a syntax error).
toml::value read_toml_file(const std::filesystem::path& file);

}  // namespace runout::config
