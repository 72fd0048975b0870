#pragma once
// A small JSON builder for metrics.json and similar reports, so that callers assemble JSON
// without including a JSON library (nlohmann_json stays inside io's .cpp files).
//
// Keys keep the order in which they were first set (setting a key again replaces its value in
// place), so files read in the order their author wrote them. Non-finite numbers (NaN, +-inf)
// have no JSON spelling: they are written as null, which every JSON reader accepts; a reader
// should take null for "not defined" (e.g. a Fahrboeschung angle of a run that never moved).
#include <concepts>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace runout::io {

class JsonObject {
 public:
  JsonObject();
  ~JsonObject();
  JsonObject(const JsonObject& other);
  JsonObject(JsonObject&& other) noexcept;
  JsonObject& operator=(const JsonObject& other);
  JsonObject& operator=(JsonObject&& other) noexcept;

  JsonObject& set(std::string_view key, double value);  // non-finite -> null
  JsonObject& set(std::string_view key, bool value);
  JsonObject& set(std::string_view key, std::string_view value);
  JsonObject& set(std::string_view key, const char* value);  // else a literal would pick bool
  JsonObject& set(std::string_view key, const JsonObject& value);
  JsonObject& set(std::string_view key, const std::vector<double>& values);  // non-finite -> null
  JsonObject& set(std::string_view key, const std::vector<std::string>& values);
  JsonObject& set(std::string_view key, const std::vector<JsonObject>& values);
  JsonObject& set_null(std::string_view key);

  // Any integer type (int, std::size_t, std::int64_t, ...), written exactly.
  template <std::integral Integer>
    requires(!std::same_as<Integer, bool>)
  JsonObject& set(std::string_view key, Integer value) {
    if constexpr (std::is_signed_v<Integer>) {
      return set_signed(key, static_cast<std::int64_t>(value));
    } else {
      return set_unsigned(key, static_cast<std::uint64_t>(value));
    }
  }

  bool contains(std::string_view key) const;
  std::size_t size() const;

  // The JSON text, pretty-printed with indent spaces a level (indent < 0: one line). Strings
  // that are not valid UTF-8 have their bad bytes replaced by U+FFFD.
  std::string dump(int indent = 2) const;

 private:
  JsonObject& set_signed(std::string_view key, std::int64_t value);
  JsonObject& set_unsigned(std::string_view key, std::uint64_t value);

  struct Value;
  Value& write_access();
  const Value& read() const;
  std::unique_ptr<Value> value_;
};

// Replaces target with json_text (a newline is appended if missing), after checking that the
// text parses as JSON. Throws OutputError when it does not, or the file cannot be written.
void write_json_atomically(const std::filesystem::path& target, std::string_view json_text);
void write_json_atomically(const std::filesystem::path& target, const JsonObject& object);

}  // namespace runout::io
