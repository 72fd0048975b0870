#include "io/csv_table.hpp"

#include <charconv>

#include "io/atomic_file.hpp"
#include "io/output_error.hpp"

namespace runout::io {
namespace {

void append_name(std::string& text, const std::string& name) {
  if (name.find_first_of(",\"\r\n") == std::string::npos) {
    text += name;
    return;
  }
  text += '"';
  for (const char c : name) {
    if (c == '"') {
      text += '"';
    }
    text += c;
  }
  text += '"';
}

void append_number(std::string& text, double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);  // shortest that reads back exactly
  text.append(buffer, result.ptr);
}

std::string csv_text(const std::vector<std::string>& columns, const std::vector<std::vector<double>>& rows) {
  std::string text;
  for (std::size_t j = 0; j < columns.size(); ++j) {
    if (j > 0) {
      text += ',';
    }
    append_name(text, columns[j]);
  }
  text += '\n';
  for (const auto& row : rows) {
    for (std::size_t j = 0; j < row.size(); ++j) {
      if (j > 0) {
        text += ',';
      }
      append_number(text, row[j]);
    }
    text += '\n';
  }
  return text;
}

}  // namespace

void write_csv_atomically(const std::filesystem::path& target, const std::vector<std::string>& columns,
                          const std::vector<std::vector<double>>& rows) {
  if (columns.empty()) {
    throw OutputError(target, "a table needs at least one column");
  }
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].size() != columns.size()) {
      throw OutputError(target, "row " + std::to_string(i) + " has " + std::to_string(rows[i].size()) +
                                    " values for " + std::to_string(columns.size()) + " columns");
    }
  }
  write_text_atomically(target, csv_text(columns, rows));
}

}  // namespace runout::io
