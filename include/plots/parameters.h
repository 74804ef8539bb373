// Parameters of registered environments and agents, in the spirit of
// OpenSpiel's LoadGame("name(key=value)"). An entry declares typed
// parameters with defaults (ParameterSpec); a user chooses one by a spec
// string, `NAME` or `NAME(key=value,...)` (`chain(horizon=100000,actions=5)`,
// `sketch(hypotheses=5)`); the registry checks every key and value against
// the declaration and hands the entry's factory a complete Parameters: every
// declared parameter, given or defaulted. A bad key or value is an InputError
// that names it and lists the valid keys with their types and defaults.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "plots/export.h"

namespace plots {

enum class ParameterType { integer, unsigned_integer, real, boolean, string };

// "int", "uint", "real", "bool", "string": the names --list and errors show.
PLOTS_API std::string type_name(ParameterType type);

// A value of one of the five types. The alternative held always matches the
// parameter's declared type.
using ParameterValue = std::variant<std::int64_t, std::uint64_t, double, bool, std::string>;

struct PLOTS_API ParameterSpec {
  std::string name;         // snake_case key
  ParameterType type = ParameterType::integer;
  ParameterValue default_value = std::int64_t{0};  // must hold `type`
  std::string description;  // one line for --list
};

using ParameterSpecs = std::vector<ParameterSpec>;

// Convenience constructors that keep the value's type and the declared type
// together.
PLOTS_API ParameterSpec integer_parameter(std::string name, std::int64_t default_value, std::string description);
PLOTS_API ParameterSpec unsigned_parameter(std::string name, std::uint64_t default_value, std::string description);
PLOTS_API ParameterSpec real_parameter(std::string name, double default_value, std::string description);
PLOTS_API ParameterSpec boolean_parameter(std::string name, bool default_value, std::string description);
PLOTS_API ParameterSpec string_parameter(std::string name, std::string default_value, std::string description);

// A value as a spec string writes it: 5, 0.25, true, a.b.c.
PLOTS_API std::string format_value(const ParameterValue& value);

// "horizon (uint, default 60): procedure length; actions (...)": what an
// error shows after "valid parameters:".
PLOTS_API std::string describe_parameters(const ParameterSpecs& specs);

// A spec string split into the name and the raw `key=value` texts, in the
// order given.
struct PLOTS_API ParsedSpec {
  std::string name;
  std::vector<std::pair<std::string, std::string>> arguments;
};

// Parses `NAME` or `NAME(key=value,...)`. Spaces around names, keys and
// values are ignored; values may not contain ',', '(' or ')'. Throws
// InputError naming `what` (e.g. "--env") and the text for an empty name, a
// missing ')' or '=', an empty key, a key given twice, or text after ')'.
PLOTS_API ParsedSpec parse_spec(const std::string& text, const std::string& what);

// Every declared parameter with its value: those given, the defaults for
// the rest. Built by resolve_parameters (or default_parameters), so a
// factory never sees an undeclared key or a value of the wrong type.
class PLOTS_API Parameters {
 public:
  Parameters() = default;

  std::int64_t integer(const std::string& name) const;
  std::uint64_t unsigned_integer(const std::string& name) const;
  double real(const std::string& name) const;
  bool boolean(const std::string& name) const;
  const std::string& string(const std::string& name) const;

  // True when the user set `name` (even to its default).
  bool given(const std::string& name) const;
  bool any_given() const;
  bool empty() const { return values_.empty(); }

  // Every parameter, sorted by name.
  const std::map<std::string, ParameterValue>& values() const { return values_; }

  // `NAME(key=value,...)` with the given parameters only, sorted by key; the
  // bare `NAME` when none was given. Parsing it gives the same choice.
  std::string spec(const std::string& name) const;

 private:
  friend Parameters resolve_parameters(const ParameterSpecs&, const std::vector<std::pair<std::string, std::string>>&,
                                       const std::string&);
  friend Parameters default_parameters(const ParameterSpecs&);
  const ParameterValue& at(const std::string& name, ParameterType type) const;

  std::map<std::string, ParameterValue> values_;
  std::map<std::string, bool> given_;
};

// Checks `arguments` against `specs` and converts them. `owner` names the
// entry in messages ("environment 'chain'"). Throws InputError for an
// unknown key (listing the valid ones with types and defaults) or a value
// that is not of the key's type.
PLOTS_API Parameters resolve_parameters(const ParameterSpecs& specs,
                              const std::vector<std::pair<std::string, std::string>>& arguments,
                              const std::string& owner);

// The arguments of `parsed` followed by `extra` (from command-line flags
// such as --hypotheses), resolved as above. A key given in both is an
// InputError.
PLOTS_API Parameters resolve_parameters(const ParameterSpecs& specs, const ParsedSpec& parsed,
                              const std::vector<std::pair<std::string, std::string>>& extra, const std::string& owner);

// Every parameter at its default.
PLOTS_API Parameters default_parameters(const ParameterSpecs& specs);

// --- bounds ---
// A parameter that sizes what is built (a chain's horizon, its number of
// actions; a benchmark's seeds) is checked against the memory before
// anything is allocated, so a value the machine cannot hold is an
// InputError at once rather than a slow march to the memory limit.

// The bytes this process can hold: the address-space limit in force
// (RLIMIT_AS, which the tools' --max-memory sets) or, without one, the
// machine's physical memory.
PLOTS_API std::uint64_t memory_the_process_can_hold();

// Throws InputError "`what` needs at least N MiB, more than the M MiB this
// process can hold" when `least_bytes`, a lower bound of what a
// configuration allocates, is more than memory_the_process_can_hold().
PLOTS_API void check_fits_in_memory(long double least_bytes, const std::string& what);

}  // namespace plots
