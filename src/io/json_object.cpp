#include "io/json_object.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "io/atomic_file.hpp"
#include "io/output_error.hpp"

namespace runout::io {

// ordered_json keeps insertion order (plain json sorts keys).
struct JsonObject::Value {
  nlohmann::ordered_json json = nlohmann::ordered_json::object();
};

namespace {

nlohmann::ordered_json number_or_null(double value) {
  return std::isfinite(value) ? nlohmann::ordered_json(value) : nlohmann::ordered_json(nullptr);
}

}  // namespace

JsonObject::JsonObject() : value_(std::make_unique<Value>()) {}
JsonObject::~JsonObject() = default;
JsonObject::JsonObject(const JsonObject& other) : value_(std::make_unique<Value>(other.read())) {}
JsonObject::JsonObject(JsonObject&& other) noexcept = default;
JsonObject& JsonObject::operator=(const JsonObject& other) {
  if (this != &other) {
    value_ = std::make_unique<Value>(other.read());
  }
  return *this;
}
JsonObject& JsonObject::operator=(JsonObject&& other) noexcept = default;

// A moved-from object holds no Value (moves stay noexcept); it reads as {} and gets a fresh
// Value when set again.
JsonObject::Value& JsonObject::write_access() {
  if (!value_) {
    value_ = std::make_unique<Value>();
  }
  return *value_;
}

const JsonObject::Value& JsonObject::read() const {
  static const Value empty;
  return value_ ? *value_ : empty;
}

JsonObject& JsonObject::set(std::string_view key, double value) {
  write_access().json[std::string(key)] = number_or_null(value);
  return *this;
}

JsonObject& JsonObject::set(std::string_view key, bool value) {
  write_access().json[std::string(key)] = value;
  return *this;
}

JsonObject& JsonObject::set(std::string_view key, std::string_view value) {
  write_access().json[std::string(key)] = std::string(value);
  return *this;
}

JsonObject& JsonObject::set(std::string_view key, const char* value) {
  return set(key, std::string_view(value == nullptr ? "" : value));
}

JsonObject& JsonObject::set(std::string_view key, const JsonObject& value) {
  write_access().json[std::string(key)] = value.read().json;
  return *this;
}

JsonObject& JsonObject::set(std::string_view key, const std::vector<double>& values) {
  auto array = nlohmann::ordered_json::array();
  for (const double value : values) {
    array.push_back(number_or_null(value));
  }
  write_access().json[std::string(key)] = std::move(array);
  return *this;
}

JsonObject& JsonObject::set(std::string_view key, const std::vector<std::string>& values) {
  write_access().json[std::string(key)] = values;
  return *this;
}

JsonObject& JsonObject::set(std::string_view key, const std::vector<JsonObject>& values) {
  auto array = nlohmann::ordered_json::array();
  for (const auto& value : values) {
    array.push_back(value.read().json);
  }
  write_access().json[std::string(key)] = std::move(array);
  return *this;
}

JsonObject& JsonObject::set_null(std::string_view key) {
  write_access().json[std::string(key)] = nullptr;
  return *this;
}

JsonObject& JsonObject::set_signed(std::string_view key, std::int64_t value) {
  write_access().json[std::string(key)] = value;
  return *this;
}

JsonObject& JsonObject::set_unsigned(std::string_view key, std::uint64_t value) {
  write_access().json[std::string(key)] = value;
  return *this;
}

bool JsonObject::contains(std::string_view key) const { return read().json.contains(std::string(key)); }

std::size_t JsonObject::size() const { return read().json.size(); }

std::string JsonObject::dump(int indent) const {
  return read().json.dump(indent, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

void write_json_atomically(const std::filesystem::path& target, std::string_view json_text) {
  if (!nlohmann::json::accept(json_text)) {
    throw OutputError(target, "the text to write is not valid JSON");
  }
  std::string text(json_text);
  if (text.empty() || text.back() != '\n') {
    text += '\n';
  }
  write_text_atomically(target, text);
}

void write_json_atomically(const std::filesystem::path& target, const JsonObject& object) {
  write_json_atomically(target, object.dump());
}

}  // namespace runout::io
