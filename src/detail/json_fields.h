// Internal helpers for reading JSON input with errors that name the file,
// the field and the position. Shared by every loader (demos, maps, recipes,
// continuous demos) so they all report problems the same way.
#pragma once

#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

#include "plots/errors.h"

namespace plots::detail {

// Parses `text`; on a syntax error throws InputError "FILE: malformed JSON at
// byte N: ...".
nlohmann::json parse_json(const std::string& text, const std::string& source);

// "FILE: field 'observations[3][2]'" style location prefixes.
std::string at(const std::string& source, const std::string& field);
std::string indexed(const std::string& field, std::size_t index);

// The member `field` of object `object`; throws if missing. `where` is the
// object's own location for messages.
const nlohmann::json& require(const nlohmann::json& object, const std::string& field,
                              const std::string& source, const std::string& where = "");

// Type checks that throw InputError "FILE: field 'F' must be TYPE, found TYPE".
void expect_array(const nlohmann::json& value, const std::string& source, const std::string& field);
void expect_object(const nlohmann::json& value, const std::string& source, const std::string& field);
std::string expect_string(const nlohmann::json& value, const std::string& source, const std::string& field);
long long expect_integer(const nlohmann::json& value, const std::string& source, const std::string& field);
double expect_number(const nlohmann::json& value, const std::string& source, const std::string& field);

}  // namespace plots::detail
