// Parameters of registered entries: spec strings NAME(key=value,...), typed
// values with defaults, and errors that name the bad key or value and list
// the valid ones.
#include <catch2/catch.hpp>

#include "plots/parameters.h"
#include "plots/errors.h"

using namespace plots;
using Catch::Contains;

namespace {

const ParameterSpecs kSpecs = {
    unsigned_parameter("horizon", 60, "procedure length"),
    integer_parameter("offset", -2, "a signed one"),
    real_parameter("rate", 0.25, "a real one"),
    boolean_parameter("verbose", false, "a flag"),
    string_parameter("sketch", "", "labels"),
};

std::string error_of(const std::function<void()>& call) {
  try {
    call();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST_CASE("A spec is a name, optionally with key=value arguments") {
  CHECK(parse_spec("chain", "--env").name == "chain");
  CHECK(parse_spec("chain", "--env").arguments.empty());
  CHECK(parse_spec("chain()", "--env").arguments.empty());
  const ParsedSpec parsed = parse_spec(" chain ( horizon = 100000 , actions=5,sketch=a.b.c.a.b.c ) ", "--env");
  CHECK(parsed.name == "chain");
  CHECK(parsed.arguments == std::vector<std::pair<std::string, std::string>>{
                                {"horizon", "100000"}, {"actions", "5"}, {"sketch", "a.b.c.a.b.c"}});
  CHECK(parse_spec("chain(sketch=)", "--env").arguments == std::vector<std::pair<std::string, std::string>>{{"sketch", ""}});
}

TEST_CASE("A malformed spec is refused, naming the flag and the text") {
  CHECK_THAT(error_of([] { parse_spec("", "--env"); }), Contains("--env ''") && Contains("no name"));
  CHECK_THAT(error_of([] { parse_spec("chain(horizon=5", "--env"); }), Contains("missing ')'"));
  CHECK_THAT(error_of([] { parse_spec("chain(horizon)", "--env"); }), Contains("'horizon' is not key=value"));
  CHECK_THAT(error_of([] { parse_spec("chain(=5)", "--env"); }), Contains("no key before '='"));
  CHECK_THAT(error_of([] { parse_spec("chain(a=1,a=2)", "--env"); }), Contains("parameter 'a' is given twice"));
  CHECK_THAT(error_of([] { parse_spec("chain(a=1)x", "--env"); }), Contains("unexpected text after ')'"));
  CHECK_THAT(error_of([] { parse_spec("chain)", "--env"); }), Contains("')' without '('"));
  CHECK_THAT(error_of([] { parse_spec("ch ain", "--agent"); }), Contains("--agent 'ch ain'") && Contains("not a name"));
  CHECK_THAT(error_of([] { parse_spec("chain(a=(1))", "--env"); }), Contains("may not contain '('"));
}

TEST_CASE("Resolved parameters hold every declared value, given or default, typed") {
  const Parameters defaults = default_parameters(kSpecs);
  CHECK(defaults.unsigned_integer("horizon") == 60);
  CHECK(defaults.integer("offset") == -2);
  CHECK(defaults.real("rate") == 0.25);
  CHECK(!defaults.boolean("verbose"));
  CHECK(defaults.string("sketch").empty());
  CHECK(!defaults.any_given());
  CHECK(defaults.spec("chain") == "chain");

  const Parameters given = resolve_parameters(
      kSpecs, {{"horizon", "100000"}, {"offset", "-7"}, {"rate", "1e-3"}, {"verbose", "true"}, {"sketch", "a.b"}},
      "environment 'chain'");
  CHECK(given.unsigned_integer("horizon") == 100000);
  CHECK(given.integer("offset") == -7);
  CHECK(given.real("rate") == 0.001);
  CHECK(given.boolean("verbose"));
  CHECK(given.string("sketch") == "a.b");
  CHECK(given.given("horizon"));
  CHECK(given.any_given());
  // The canonical spec lists the given parameters by key and reads back the same.
  CHECK(given.spec("chain") == "chain(horizon=100000,offset=-7,rate=0.001,sketch=a.b,verbose=true)");
  const ParsedSpec again = parse_spec(given.spec("chain"), "--env");
  CHECK(resolve_parameters(kSpecs, again.arguments, "environment 'chain'").values() == given.values());

  // Setting a value to its default still counts as given.
  CHECK(resolve_parameters(kSpecs, {{"horizon", "60"}}, "x").given("horizon"));
}

TEST_CASE("A bad key or value names it and lists the valid parameters with types and defaults") {
  const std::string unknown = error_of([] { resolve_parameters(kSpecs, {{"horizn", "5"}}, "environment 'chain'"); });
  CHECK_THAT(unknown, Contains("environment 'chain' has no parameter 'horizn'") &&
                          Contains("horizon (uint, default 60): procedure length") &&
                          Contains("rate (real, default 0.25)") && Contains("sketch (string, default \"\")"));
  CHECK_THAT(error_of([] { resolve_parameters({}, {{"hypotheses", "5"}}, "agent 'bps'"); }),
             Contains("agent 'bps' has no parameter 'hypotheses'; valid parameters: none"));

  auto value_error = [](const std::string& key, const std::string& value) {
    return error_of([&] { resolve_parameters(kSpecs, {{key, value}}, "environment 'chain'"); });
  };
  CHECK_THAT(value_error("horizon", "-1"), Contains("parameter 'horizon' of environment 'chain' must be a non-negative "
                                                    "whole number, got '-1'"));
  CHECK_THAT(value_error("horizon", "lots"), Contains("non-negative whole number"));
  CHECK_THAT(value_error("horizon", "99999999999999999999999"), Contains("non-negative whole number"));
  CHECK_THAT(value_error("horizon", ""), Contains("got ''"));
  CHECK_THAT(value_error("offset", "1.5"), Contains("must be a whole number"));
  CHECK_THAT(value_error("rate", "fast"), Contains("must be a finite number"));
  CHECK_THAT(value_error("rate", "inf"), Contains("must be a finite number"));
  CHECK_THAT(value_error("verbose", "yes"), Contains("must be true or false"));
}

TEST_CASE("A malformed declaration is a programming error, not an input error") {
  ParameterSpec wrong = unsigned_parameter("horizon", 60, "");
  wrong.type = ParameterType::string;  // the default is not a string
  CHECK_THROWS_AS(default_parameters({wrong}), Error);
  CHECK_THROWS_AS(default_parameters({unsigned_parameter("a", 1, ""), unsigned_parameter("a", 2, "")}), Error);
  const Parameters parameters = default_parameters(kSpecs);
  CHECK_THROWS_AS(parameters.integer("horizon"), Error);   // declared as uint
  CHECK_THROWS_AS(parameters.integer("missing"), Error);
}
