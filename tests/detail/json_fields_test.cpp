// The shared JSON reading rules every plots file format follows: a field
// given twice, a number beyond double's range and a syntax error are refused
// naming the field; integers are checked against their reader's range
// without wrapping; strings from files reach messages escaped.
#include <catch2/catch.hpp>

#include <limits>

#include "detail/json_fields.h"

using namespace plots;
using Catch::Contains;

namespace {

std::string parse_error(const std::string& text) {
  try {
    detail::parse_json(text, "f.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

template <class Read>
std::string read_error(const Read& read) {
  try {
    read();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("A field given twice is refused, naming it with its path") {
  CHECK_THAT(parse_error(R"({"a": 1, "a": 2})"), Contains("f.json: field 'a' is given twice"));
  CHECK_THAT(parse_error(R"({"list": [{"x": 1}, {"y": 1, "y": 2}]})"), Contains("field 'list[1].y' is given twice"));
  // The same key in two different objects is fine.
  CHECK(parse_error(R"({"p": {"x": 1}, "q": {"x": 1}})").empty());
}

TEST_CASE("A number beyond double's range names its field and byte") {
  const std::string message = parse_error(R"({"observations": [[0, 1e400]]})");
  CHECK_THAT(message, Contains("field 'observations[0][1]'") && Contains("at byte") && Contains("1e400"));
  CHECK_THAT(parse_error("-1e999"), Contains("(top level)") && Contains("-1e999"));
}

TEST_CASE("A syntax error names the byte and the field being read") {
  const std::string message = parse_error(R"({"start": {"x": 1, "y": }})");
  CHECK_THAT(message, Contains("malformed JSON at byte") && Contains("in field 'start.y'"));
  CHECK_THAT(parse_error(""), Contains("malformed JSON"));
}

TEST_CASE("Nesting deeper than the limit is refused") {
  const std::size_t depth = detail::kMaxJsonDepth + 1;
  CHECK_THAT(parse_error(std::string(depth, '[') + std::string(depth, ']')), Contains("deeper than"));
  const std::size_t allowed = detail::kMaxJsonDepth;
  CHECK(parse_error(std::string(allowed, '[') + std::string(allowed, ']')).empty());
}

TEST_CASE("quoted() escapes control characters, NUL, quotes and C1 controls") {
  CHECK(detail::quoted("plain") == "'plain'");
  CHECK(detail::quoted("a\x1b[31mred") == "'a\\u001b[31mred'");
  CHECK(detail::quoted(std::string("cut\0here", 8)) == "'cut\\u0000here'");
  CHECK(detail::quoted("say \"hi\", it's\n") == "'say \"hi\", it\\'s\\n'");
  CHECK(detail::quoted("back\\slash") == "'back\\\\slash'");
  CHECK(detail::quoted("\xc2\x9b" "2J") == "'\\u009b2J'");  // CSI as a C1 control
  CHECK(detail::quoted("caf\xc3\xa9") == "'caf\xc3\xa9'");   // ordinary UTF-8 is kept
  CHECK(detail::quoted("bad \xff byte").find('\xff') == std::string::npos);
  // A key from the file is escaped where a message names the field.
  CHECK_THAT(detail::at("f.json", "inventory.\x1b[2J"), Contains("inventory.\\u001b[2J"));
}

TEST_CASE("Integers are checked against their range as the file wrote them, never wrapped") {
  const auto parsed = detail::parse_json(R"({"big": 18446744073709551615, "huge": 99999999999999999999,
                                               "negative": -5, "fraction": 2.5, "whole": 7})",
                                           "f.json");
  const nlohmann::json& document = parsed.value();
  const std::string big = read_error([&] { detail::expect_integer(document["big"], "f.json", "big", -10, 10); });
  CHECK_THAT(big, Contains("field 'big' is 18446744073709551615, outside the range -10 .. 10"));
  CHECK_THAT(read_error([&] { detail::expect_integer(document["huge"], "f.json", "huge", 0, 10); }),
             Contains("field 'huge'") && Contains("outside the range"));
  CHECK_THAT(read_error([&] { detail::expect_integer(document["negative"], "f.json", "negative", 0, 10); }),
             Contains("is -5, outside the range 0 .. 10"));
  CHECK_THAT(read_error([&] { detail::expect_integer(document["fraction"], "f.json", "fraction", 0, 10); }),
             Contains("must be an integer"));
  CHECK(detail::expect_integer(document["whole"], "f.json", "whole", 7, 7) == 7);

  CHECK(detail::expect_unsigned(document["big"], "f.json", "big") == std::numeric_limits<std::uint64_t>::max());
  CHECK_THAT(read_error([&] { detail::expect_unsigned(document["negative"], "f.json", "negative"); }),
             Contains("is -5, outside the range 0 .. 18446744073709551615"));
  CHECK_THAT(read_error([&] { detail::expect_unsigned(document["huge"], "f.json", "huge"); }),
             Contains("outside the range"));
}

TEST_CASE("Unknown fields are refused, naming the field and the known ones") {
  const auto parsed = detail::parse_json(R"({"start": {"x": 1, "z": 2}})", "f.json");
  const nlohmann::json& document = parsed.value();
  CHECK(read_error([&] { detail::expect_known_fields(document, {"start"}, "f.json", ""); }).empty());
  CHECK_THAT(read_error([&] { detail::expect_known_fields(document["start"], {"x", "y"}, "f.json", "start"); }),
             Contains("field 'start.z' is not a known field here; known fields: x, y"));
}
