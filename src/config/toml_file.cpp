// One TOML file read with the limits and messages of the site files (toml_file.hpp), and the
// hints for values written as a tired person writes them.
#include "config/toml_file.hpp"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <regex>
#include <sstream>
#include <vector>

#include "config/site_config.hpp"  // ConfigError
#include "config/site_schema.hpp"

namespace runout::config {

namespace fs = std::filesystem;
using schema::excerpt;
using schema::format_number;

std::string trim(const std::string& text) {
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return {};
  return text.substr(first, text.find_last_not_of(" \t\r\n") - first + 1);
}

namespace {

// A number matched by the patterns below. std::strtod, not std::stod: stod throws on underflow
// ("0.000...1%"), and a hint must never fail.
double parse_number(const std::string& text) { return std::strtod(text.c_str(), nullptr); }

// Longest line or text the regular expressions below look at (see hint_for_number_text).
constexpr std::size_t longest_hinted_text = 200;

}  // namespace

// Why a quoted text is not the number it looks like (the usual 2 a.m. slips), with the line to
// write instead.
std::string hint_for_number_text(const std::string& text, const std::string& leaf, const std::string& unit) {
  // A number a person writes is short; std::regex (libstdc++) recurses once per character it
  // matches, so a text of 100,000 digits would overflow the stack.
  if (text.size() > longest_hinted_text) return {};
  static const std::regex plain_number(R"(\s*[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?\s*)");
  static const std::regex number_with_unit(R"(\s*([-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?)\s*([A-Za-z/0-9]+)\s*)");
  static const std::regex comma_decimal(R"(\s*[-+]?\d+,\d+\s*)");
  static const std::regex percent(R"(\s*[-+]?(\d+\.?\d*|\.\d+)\s*%\s*)");
  std::smatch match;
  if (std::regex_match(text, plain_number)) return "; remove the quotes: " + leaf + " = " + trim(text);
  if (std::regex_match(text, match, number_with_unit)) {
    const std::string written_unit = match[4];
    if (unit.empty() || written_unit == unit) {
      return "; write the number alone, without quotes or unit: " + leaf + " = " + std::string(match[1]);
    }
    return "; write the number alone, without quotes, converted from " + written_unit + " to " + unit;
  }
  if (std::regex_match(text, comma_decimal)) {
    std::string fixed = trim(text);
    std::replace(fixed.begin(), fixed.end(), ',', '.');
    return "; use a decimal point, without quotes: " + leaf + " = " + fixed;
  }
  if (std::regex_match(text, match, percent)) {
    return "; write a percent as a fraction (" + trim(text) + " -> " + leaf + " = " +
           format_number(parse_number(match[1]) / 100.0) + ")";
  }
  return {};
}

namespace {

// A line of toml11's report made short enough for the regular expressions (see
// hint_for_number_text): runs of one character (the spaces before a column marker, the ~~~ under a
// long token) squeezed to 8, then the rest cut.
std::string shortened(const std::string& line) {
  if (line.size() <= longest_hinted_text) return line;
  constexpr std::size_t longest_run = 8;
  std::string squeezed;
  std::size_t run = 0;
  for (std::size_t k = 0; k < line.size(); ++k) {
    run = k > 0 && line[k] == line[k - 1] ? run + 1 : 1;
    if (run <= longest_run) squeezed += line[k];
  }
  const std::size_t cut = schema::character_boundary(squeezed, longest_hinted_text);
  return cut < squeezed.size() ? squeezed.substr(0, cut) + "... (" + std::to_string(line.size()) + " bytes)" : squeezed;
}

// The unit of the keys named `leaf` (the last part of a dotted key), if any key of a site or material
// file has that name; a leaf names one quantity wherever it appears, so the first match is the unit.
std::optional<std::string> unit_of_leaf(const std::string& leaf) {
  for (const auto& key : schema::site_keys()) {
    if (key.leaf() == leaf) return key.unit.name;
  }
  for (const auto& key : schema::material_keys()) {
    if (key.leaf() == leaf) return key.unit.name;
  }
  return std::nullopt;
}

// toml11's multi-line report ("[error] toml::parse_table: invalid line format / --> file / 5 |
// cell_size_m = 0,6 / ^--- expected newline, but got ','.") as one line, plus a hint for the slips
// that cause most syntax errors. The file and line travel in ConfigError, not in the text.
std::string clean_toml_message(const std::string& what) {
  static const std::regex colour("\x1b\\[[0-9;]*m");
  static const std::regex source_line(R"(^\s*(\d+) \| (.*)$)");
  static const std::regex marker_line(R"(^\s*\| *[\^~]+-* ?(.*)$)");
  std::string text;
  std::istringstream raw_lines(what);
  for (std::string raw; std::getline(raw_lines, raw);) text += std::regex_replace(shortened(raw), colour, "") + "\n";
  std::istringstream lines(text);
  std::string headline;
  std::getline(lines, headline);
  headline = std::regex_replace(headline, std::regex(R"(^\[error\]\s*(toml::\w+: )?)"), "");
  std::string message = trim(headline);
  while (!message.empty() && message.back() == '.') message.pop_back();
  std::vector<std::string> sources;
  std::string line;
  std::string current_number;
  std::string current_source;
  std::smatch match;
  while (std::getline(lines, line)) {
    if (std::regex_match(line, match, source_line)) {
      current_number = match[1];
      current_source = trim(match[2]);
      sources.push_back(current_source);
    } else if (!current_number.empty() && std::regex_match(line, match, marker_line)) {
      message += "; line " + current_number + " `" + current_source + "`";
      std::string note = trim(match[1]);
      while (!note.empty() && note.back() == '.') note.pop_back();
      if (!note.empty() && note != "here") message += ": " + note;
      current_number.clear();
    }
  }
  // The hints quote the offending line as it should read.
  const std::string offending = sources.empty() ? std::string{} : sources.back();
  static const std::regex comma_decimal(R"(^([\w.-]+)\s*=\s*([-+]?\d+),(\d+)\s*(#.*)?$)");
  static const std::regex percent(R"(^([\w.-]+)\s*=\s*([-+]?(\d+\.?\d*|\.\d+))\s*%)");
  static const std::regex unit_after_number(R"(^([\w.-]+)\s*=\s*([-+]?[\d.]+([eE][-+]?\d+)?)\s*([A-Za-z][A-Za-z/0-9]*))");
  static const std::regex bare_word(R"(^([\w.-]+)\s*=\s*([A-Za-z_][A-Za-z0-9_.-]*)\s*(#.*)?$)");
  if (std::regex_search(offending, match, comma_decimal)) {
    message += ". A comma decimal? Write " + std::string(match[1]) + " = " + std::string(match[2]) + "." +
               std::string(match[3]);
  } else if (std::regex_search(offending, match, percent)) {
    message += ". A percent? Write it as a fraction: " + std::string(match[1]) + " = " +
               format_number(parse_number(match[2]) / 100.0);
  } else if (std::regex_search(offending, match, unit_after_number)) {
    const std::string key = match[1];
    const std::string written_unit = match[4];
    const std::optional<std::string> unit = unit_of_leaf(key.substr(key.rfind('.') + 1));
    message += ". A unit after the number? Units are in the key names: ";
    if (unit && !unit->empty() && *unit != written_unit) {
      message += "write the number in " + *unit + ", converted from " + written_unit + ", alone: " + key + " = ...";
    } else {
      message += key + " = " + std::string(match[2]);
    }
  } else if (std::regex_search(offending, match, bare_word)) {
    message += ". Text values need double quotes: " + std::string(match[1]) + " = \"" + std::string(match[2]) + "\"";
  } else if (message.find("already exists") != std::string::npos) {
    message += ". Each key, and each [table], may appear only once in a file";
  }
  // The quoted source line may hold any byte of the file: control characters are written out.
  return excerpt(message, message.size());
}

// toml11 parses arrays and inline tables by recursion, a chain of stack frames a level, and builds
// dotted keys part by part in time that grows with the square of their number: 10,000 nested '['
// overflow the stack, a table header of 20,000 dotted parts takes 15 s. Site and material files
// hold no arrays or inline tables and keys of at most three parts, so a few levels are already a
// mistake; deeper nesting is refused before toml11 sees it.
constexpr int deepest_nesting = 32;

}  // namespace

// The line (1-based) where the text first nests deeper than deepest_nesting, outside strings and
// comments: brackets and braces open at once (arrays, inline tables, table headers), or dotted
// parts of one key or table header; 0 when it never does.
int line_of_deep_nesting(const std::string& text) {
  enum class Inside { value, comment, basic, literal, multiline_basic, multiline_literal };
  Inside inside = Inside::value;
  std::vector<char> open;  // the brackets and braces open here
  bool in_key = true;      // at a key or a table header, whose dots separate parts
  int key_parts = 1;
  int line = 1;
  auto start_key = [&] {
    in_key = true;
    key_parts = 1;
  };
  for (std::size_t k = 0; k < text.size(); ++k) {
    const char c = text[k];
    const bool triple = k + 2 < text.size() && text[k + 1] == c && text[k + 2] == c;
    if (c == '\n') ++line;
    switch (inside) {
      case Inside::value:
        if (c == '#') inside = Inside::comment;
        if (c == '"') inside = triple ? Inside::multiline_basic : Inside::basic;
        if (c == '\'') inside = triple ? Inside::multiline_literal : Inside::literal;
        if ((c == '"' || c == '\'') && triple) k += 2;
        if (c == '=') in_key = false;
        if (c == '.' && in_key && ++key_parts > deepest_nesting) return line;
        if (c == '[' || c == '{') {
          open.push_back(c);
          if (static_cast<int>(open.size()) > deepest_nesting) return line;
          if (c == '{') start_key();  // an inline table's keys follow
        }
        if ((c == ']' || c == '}') && !open.empty()) open.pop_back();
        if (c == ',' && !open.empty() && open.back() == '{') start_key();
        if (c == '\n' && open.empty()) start_key();
        break;
      case Inside::comment:
        if (c == '\n') {
          inside = Inside::value;
          if (open.empty()) start_key();
        }
        break;
      case Inside::basic:
      case Inside::multiline_basic:
        if (c == '\\') {
          if (k + 1 < text.size() && text[k + 1] == '\n') ++line;
          ++k;  // the escaped character cannot end the string
        } else if (c == '"' && (inside == Inside::basic || triple)) {
          if (triple && inside == Inside::multiline_basic) k += 2;
          inside = Inside::value;
        } else if (c == '\n' && inside == Inside::basic) {
          inside = Inside::value;  // an unterminated string: toml11 reports it
          if (open.empty()) start_key();
        }
        break;
      case Inside::literal:
      case Inside::multiline_literal:
        if (c == '\'' && (inside == Inside::literal || triple)) {
          if (triple && inside == Inside::multiline_literal) k += 2;
          inside = Inside::value;
        } else if (c == '\n' && inside == Inside::literal) {
          inside = Inside::value;
          if (open.empty()) start_key();
        }
        break;
    }
  }
  return 0;
}

namespace {

constexpr std::size_t largest_file_bytes = std::size_t{16} << 20;

std::string deep_nesting_message() {
  return "arrays, inline tables or dotted keys nested more than " + std::to_string(deepest_nesting) +
         " levels deep; site and material files hold only plain keys under [tables]";
}

}  // namespace

toml::value read_toml_file(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ConfigError(file, 0, "", "cannot be opened for reading");
  // Read in pieces up to the limit: a path such as /proc/kcore names a "regular file" of
  // unbounded size.
  std::string text;
  std::vector<char> piece(1 << 16);
  while (in.read(piece.data(), static_cast<std::streamsize>(piece.size())) || in.gcount() > 0) {
    text.append(piece.data(), static_cast<std::size_t>(in.gcount()));
    if (text.size() > largest_file_bytes) {
      throw ConfigError(file, 0, "", "is larger than " + std::to_string(largest_file_bytes >> 20) +
                                         " MiB; a site or material file is a few kB of text");
    }
  }
  if (const int line = line_of_deep_nesting(text); line > 0) throw ConfigError(file, line, "", deep_nesting_message());
  try {
    std::istringstream parsed(text);
    return toml::parse(parsed, file.string());
  } catch (const toml::exception& error) {
    throw ConfigError(file, static_cast<int>(error.location().line()), "",
                      "TOML syntax error: " + clean_toml_message(error.what()));
  }
}

std::optional<std::string> scalar_text(const toml::value& value) {
  switch (value.type()) {
    case toml::value_t::boolean:
      return value.as_boolean() ? "true" : "false";
    case toml::value_t::integer:
      return std::to_string(value.as_integer());
    case toml::value_t::floating:
      return schema::format_number(value.as_floating());
    default:
      return std::nullopt;
  }
}

}  // namespace runout::config
