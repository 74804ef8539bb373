// Internal helpers for reading JSON input with errors that name the file,
// the field and the position. Shared by every loader (demos, maps, recipes,
// continuous demos, plan files) so they all report problems the same way and
// follow one rule: a field appears at most once, a field the format does not
// know is an error, and an integer outside the range its reader can hold is
// refused rather than wrapped.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "plots/errors.h"

namespace plots::detail {

// Objects and arrays nested deeper than this are refused: no plots format
// nests more than four levels, and deep nesting only costs stack later.
inline constexpr std::size_t kMaxJsonDepth = 64;

// A parsed file that frees itself without allocating. nlohmann's destructor
// first reserves a work list as long as the array or object it frees; near
// the --max-memory limit that allocation fails inside a destructor, and the
// program ends in std::terminate instead of reporting "out of memory" (a
// million-observation demo at 150-170 MiB did). A JsonDocument empties its
// tree bottom-up first (the depth is at most kMaxJsonDepth), so what is left
// for nlohmann to free is empty arrays, empty objects and scalars.
class JsonDocument {
 public:
  explicit JsonDocument(nlohmann::json value) : value_(std::move(value)) {}
  JsonDocument(JsonDocument&&) noexcept = default;
  JsonDocument& operator=(JsonDocument&&) = delete;
  JsonDocument(const JsonDocument&) = delete;
  JsonDocument& operator=(const JsonDocument&) = delete;
  ~JsonDocument();

  const nlohmann::json& value() const { return value_; }

 private:
  nlohmann::json value_;
};

// Parses `text`; throws InputError naming `source` and, where it can, the
// field: "FILE: malformed JSON at byte N (in field 'F'): ...", a field given
// twice in one object, a number beyond double's range (1e400) with its field
// and byte, nesting deeper than kMaxJsonDepth.
JsonDocument parse_json(const std::string& text, const std::string& source);

// `text` as a message may show it: in single quotes, with control
// characters (escape sequences, NUL) written as JSON escapes (\u001b),
// quotes and backslashes escaped and invalid UTF-8 replaced, so a string
// from a file can neither drive the terminal nor cut the message short.
std::string quoted(const std::string& text);

// "FILE: field 'observations[3][2]'" style location prefixes; the field is
// escaped as quoted() does (it may hold a key read from the file).
std::string at(const std::string& source, const std::string& field);
std::string indexed(const std::string& field, std::size_t index);

// The member `field` of object `object`; throws if missing. `where` is the
// object's own location for messages.
const nlohmann::json& require(const nlohmann::json& object, const std::string& field,
                              const std::string& source, const std::string& where = "");

// Refuses members of `object` not named in `known`, naming the first such
// member and listing the known ones: a misspelt optional field ("inventroy")
// would otherwise be ignored without a word. `where` is the object's own
// location ("" for the top level).
void expect_known_fields(const nlohmann::json& object, const std::vector<std::string>& known,
                         const std::string& source, const std::string& where);

// Type checks that throw InputError "FILE: field 'F' must be TYPE, found TYPE".
void expect_array(const nlohmann::json& value, const std::string& source, const std::string& field);
void expect_object(const nlohmann::json& value, const std::string& source, const std::string& field);
std::string expect_string(const nlohmann::json& value, const std::string& source, const std::string& field);
double expect_number(const nlohmann::json& value, const std::string& source, const std::string& field);

// An integer in [minimum, maximum]; anything else (a fraction, a value
// outside the range, one beyond 64 bits) throws InputError naming the field
// and printing the value as the file wrote it, never wrapped.
long long expect_integer(const nlohmann::json& value, const std::string& source, const std::string& field,
                         long long minimum, long long maximum);

// An integer in [0, 2^64 - 1] (seeds, counts stored as unsigned).
std::uint64_t expect_unsigned(const nlohmann::json& value, const std::string& source, const std::string& field);

}  // namespace plots::detail
