#pragma once
// Internal to config (includes toml.hpp; never include it from another module): one TOML file
// read with the limits and messages of the site files (size, nesting, syntax errors with lines),
// and the hints for values written as a tired person writes them (toml_file.cpp).
#include <toml.hpp>

#include <filesystem>
#include <optional>
#include <string>

namespace runout::config {

// Throws ConfigError naming the file (and the line of a syntax error).
toml::value read_toml_file(const std::filesystem::path& file);

// A boolean or number as a person writes it ("true", "3", "0.0125"); nothing for other types.
std::optional<std::string> scalar_text(const toml::value& value);

// The line (1-based) where a text first nests deeper than a site file ever needs (arrays, inline
// tables or dotted key parts, outside strings and comments); 0 when it never does. Such a text is
// refused before toml11 sees it, whose recursion it would overflow.
int line_of_deep_nesting(const std::string& text);

// Why a quoted text is not the number it looks like ("0.01", "25 deg", "0,5", "5 %"), with the line
// to write instead ("; remove the quotes: cell_size_m = 0.01"); "" when it does not look like one.
// `leaf` is the key's last part, `unit` its unit's name ("" if none).
std::string hint_for_number_text(const std::string& text, const std::string& leaf, const std::string& unit);

// The text without leading and trailing blanks (spaces, tabs, line ends).
std::string trim(const std::string& text);

}  // namespace runout::config
