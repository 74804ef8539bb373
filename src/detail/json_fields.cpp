#include "detail/json_fields.h"

namespace plots::detail {

nlohmann::json parse_json(const std::string& text, const std::string& source) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(source + ": malformed JSON at byte " + std::to_string(e.byte) + ": " + e.what());
  } catch (const nlohmann::json::out_of_range& e) {
    // nlohmann refuses a literal beyond double's range (1e999) with
    // out_of_range rather than parse_error; it would be an infinite value.
    throw InputError(source + ": a number is out of range (infinite values are not allowed): " + e.what());
  }
}

std::string at(const std::string& source, const std::string& field) {
  return source + ": field '" + field + "'";
}

std::string indexed(const std::string& field, std::size_t index) {
  return field + "[" + std::to_string(index) + "]";
}

const nlohmann::json& require(const nlohmann::json& object, const std::string& field,
                              const std::string& source, const std::string& where) {
  const std::string full = where.empty() ? field : where + "." + field;
  auto it = object.find(field);
  if (it == object.end()) throw InputError(at(source, full) + " is missing");
  return *it;
}

namespace {
std::string type_name(const nlohmann::json& value) {
  if (value.is_number_integer()) return "integer";
  if (value.is_number()) return "number";
  return value.type_name();
}

[[noreturn]] void mistyped(const nlohmann::json& value, const std::string& source, const std::string& field,
                           const std::string& expected) {
  throw InputError(at(source, field) + " must be " + expected + ", found " + type_name(value));
}
}  // namespace

void expect_array(const nlohmann::json& value, const std::string& source, const std::string& field) {
  if (!value.is_array()) mistyped(value, source, field, "an array");
}

void expect_object(const nlohmann::json& value, const std::string& source, const std::string& field) {
  if (!value.is_object()) mistyped(value, source, field, "an object");
}

std::string expect_string(const nlohmann::json& value, const std::string& source, const std::string& field) {
  if (!value.is_string()) mistyped(value, source, field, "a string");
  return value.get<std::string>();
}

long long expect_integer(const nlohmann::json& value, const std::string& source, const std::string& field) {
  if (!value.is_number_integer()) mistyped(value, source, field, "an integer");
  return value.get<long long>();
}

double expect_number(const nlohmann::json& value, const std::string& source, const std::string& field) {
  if (!value.is_number()) mistyped(value, source, field, "a number");
  return value.get<double>();
}

}  // namespace plots::detail
