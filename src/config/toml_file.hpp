#pragma once
// Internal to config (includes toml.hpp; never include it from another module): one TOML file
// read with the limits and messages of the site files (size, nesting, syntax errors with lines).
#include <toml.hpp>

#include <filesystem>
#include <optional>
#include <string>

namespace runout::config {

// Throws ConfigError naming the file (and the line of a syntax error).
toml::value read_toml_file(const std::filesystem::path& file);

// A boolean or number as a person writes it ("true", "3", "0.0125"); nothing for other types.
std::optional<std::string> scalar_text(const toml::value& value);

}  // namespace runout::config
