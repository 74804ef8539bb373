#include "plots/parameters.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <set>

#include "plots/errors.h"

namespace plots {

std::string type_name(ParameterType type) {
  switch (type) {
    case ParameterType::integer: return "int";
    case ParameterType::unsigned_integer: return "uint";
    case ParameterType::real: return "real";
    case ParameterType::boolean: return "bool";
    case ParameterType::string: return "string";
  }
  return "unknown";
}

ParameterSpec integer_parameter(std::string name, std::int64_t default_value, std::string description) {
  return {std::move(name), ParameterType::integer, default_value, std::move(description)};
}
ParameterSpec unsigned_parameter(std::string name, std::uint64_t default_value, std::string description) {
  return {std::move(name), ParameterType::unsigned_integer, default_value, std::move(description)};
}
ParameterSpec real_parameter(std::string name, double default_value, std::string description) {
  return {std::move(name), ParameterType::real, default_value, std::move(description)};
}
ParameterSpec boolean_parameter(std::string name, bool default_value, std::string description) {
  return {std::move(name), ParameterType::boolean, default_value, std::move(description)};
}
ParameterSpec string_parameter(std::string name, std::string default_value, std::string description) {
  return {std::move(name), ParameterType::string, std::move(default_value), std::move(description)};
}

std::string format_value(const ParameterValue& value) {
  struct Format {
    std::string operator()(std::int64_t v) const { return std::to_string(v); }
    std::string operator()(std::uint64_t v) const { return std::to_string(v); }
    std::string operator()(bool v) const { return v ? "true" : "false"; }
    std::string operator()(const std::string& v) const { return v; }
    std::string operator()(double v) const {
      // The shortest of %.15g .. %.17g that reads back as the same double.
      char text[40];
      for (int precision = 15; precision <= 17; ++precision) {
        std::snprintf(text, sizeof text, "%.*g", precision, v);
        if (std::strtod(text, nullptr) == v) break;
      }
      return text;
    }
  };
  return std::visit(Format{}, value);
}

std::string describe_parameters(const ParameterSpecs& specs) {
  if (specs.empty()) return "none";
  std::string text;
  for (const ParameterSpec& spec : specs) {
    if (!text.empty()) text += "; ";
    const std::string value = format_value(spec.default_value);
    text += spec.name + " (" + type_name(spec.type) + ", default " + (value.empty() ? "\"\"" : value) + ")";
    if (!spec.description.empty()) text += ": " + spec.description;
  }
  return text;
}

namespace {

std::string trimmed(const std::string& text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  const auto last = text.find_last_not_of(" \t");
  return text.substr(first, last - first + 1);
}

bool is_name(const std::string& text) {
  if (text.empty()) return false;
  for (unsigned char c : text) {
    if (!(std::isalnum(c) || c == '_' || c == '-' || c == '.')) return false;
  }
  return true;
}

}  // namespace

ParsedSpec parse_spec(const std::string& text, const std::string& what) {
  const std::string quoted = what + " '" + text + "'";
  ParsedSpec parsed;
  const auto open = text.find('(');
  const auto close = text.find(')', open == std::string::npos ? 0 : open);
  if (open == std::string::npos && close != std::string::npos) throw InputError(quoted + ": ')' without '('");
  parsed.name = trimmed(text.substr(0, open));
  if (parsed.name.empty()) throw InputError(quoted + ": no name before the parameters");
  if (!is_name(parsed.name)) {
    throw InputError(quoted + ": '" + parsed.name + "' is not a name (letters, digits, '_', '-', '.')");
  }
  if (open == std::string::npos) return parsed;
  if (close == std::string::npos) throw InputError(quoted + ": missing ')' after the parameters");
  const std::string inside = text.substr(open + 1, close - open - 1);
  if (inside.find('(') != std::string::npos) throw InputError(quoted + ": a value may not contain '('");
  if (!trimmed(text.substr(close + 1)).empty()) {
    throw InputError(quoted + ": unexpected text after ')': '" + text.substr(close + 1) + "'");
  }
  if (trimmed(inside).empty()) return parsed;  // NAME() is NAME

  std::set<std::string> seen;
  std::size_t start = 0;
  while (start <= inside.size()) {
    const auto comma = inside.find(',', start);
    const std::string item = inside.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const auto equals = item.find('=');
    if (equals == std::string::npos) {
      throw InputError(quoted + ": '" + trimmed(item) + "' is not key=value");
    }
    const std::string key = trimmed(item.substr(0, equals));
    const std::string value = trimmed(item.substr(equals + 1));
    if (key.empty()) throw InputError(quoted + ": a parameter has no key before '='");
    if (!seen.insert(key).second) throw InputError(quoted + ": parameter '" + key + "' is given twice");
    parsed.arguments.emplace_back(key, value);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return parsed;
}

namespace {

[[noreturn]] void bad_value(const ParameterSpec& spec, const std::string& text, const std::string& owner,
                            const std::string& expected) {
  throw InputError("parameter '" + spec.name + "' of " + owner + " must be " + expected + ", got '" + text + "'");
}

ParameterValue convert(const ParameterSpec& spec, const std::string& text, const std::string& owner) {
  switch (spec.type) {
    case ParameterType::integer: {
      errno = 0;
      char* end = nullptr;
      const long long value = std::strtoll(text.c_str(), &end, 10);
      if (text.empty() || *end != '\0' || errno == ERANGE) bad_value(spec, text, owner, "a whole number");
      return static_cast<std::int64_t>(value);
    }
    case ParameterType::unsigned_integer: {
      // strtoull accepts "-1" (as 2^64 - 1); a non-negative value must not.
      const bool digits = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
      errno = 0;
      const unsigned long long value = digits ? std::strtoull(text.c_str(), nullptr, 10) : 0;
      if (!digits || errno == ERANGE) bad_value(spec, text, owner, "a non-negative whole number");
      return static_cast<std::uint64_t>(value);
    }
    case ParameterType::real: {
      errno = 0;
      char* end = nullptr;
      const double value = std::strtod(text.c_str(), &end);
      if (text.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(value)) {
        bad_value(spec, text, owner, "a finite number");
      }
      return value;
    }
    case ParameterType::boolean:
      if (text == "true" || text == "1") return true;
      if (text == "false" || text == "0") return false;
      bad_value(spec, text, owner, "true or false");
    case ParameterType::string: return text;
  }
  bad_value(spec, text, owner, "of a known type");
}

}  // namespace

Parameters resolve_parameters(const ParameterSpecs& specs,
                              const std::vector<std::pair<std::string, std::string>>& arguments,
                              const std::string& owner) {
  Parameters parameters = default_parameters(specs);
  for (const auto& [key, text] : arguments) {
    const ParameterSpec* spec = nullptr;
    for (const ParameterSpec& candidate : specs) {
      if (candidate.name == key) spec = &candidate;
    }
    if (!spec) {
      throw InputError(owner + " has no parameter '" + key + "'; valid parameters: " + describe_parameters(specs));
    }
    parameters.values_[key] = convert(*spec, text, owner);
    parameters.given_[key] = true;
  }
  return parameters;
}

Parameters resolve_parameters(const ParameterSpecs& specs, const ParsedSpec& parsed,
                              const std::vector<std::pair<std::string, std::string>>& extra, const std::string& owner) {
  std::vector<std::pair<std::string, std::string>> arguments = parsed.arguments;
  for (const auto& argument : extra) {
    for (const auto& given : parsed.arguments) {
      if (given.first == argument.first) throw InputError(owner + ": parameter '" + argument.first + "' is given twice");
    }
    arguments.push_back(argument);
  }
  return resolve_parameters(specs, arguments, owner);
}

Parameters default_parameters(const ParameterSpecs& specs) {
  Parameters parameters;
  for (const ParameterSpec& spec : specs) {
    if (spec.default_value.index() != static_cast<std::size_t>(spec.type)) {
      throw Error("parameter '" + spec.name + "': the default is not a " + type_name(spec.type));
    }
    if (!parameters.values_.emplace(spec.name, spec.default_value).second) {
      throw Error("parameter '" + spec.name + "' is declared twice");
    }
    parameters.given_[spec.name] = false;
  }
  return parameters;
}

const ParameterValue& Parameters::at(const std::string& name, ParameterType type) const {
  auto it = values_.find(name);
  if (it == values_.end()) throw Error("no parameter '" + name + "' is declared");
  if (it->second.index() != static_cast<std::size_t>(type)) {
    throw Error("parameter '" + name + "' is not declared as " + type_name(type));
  }
  return it->second;
}

std::int64_t Parameters::integer(const std::string& name) const {
  return std::get<std::int64_t>(at(name, ParameterType::integer));
}
std::uint64_t Parameters::unsigned_integer(const std::string& name) const {
  return std::get<std::uint64_t>(at(name, ParameterType::unsigned_integer));
}
double Parameters::real(const std::string& name) const { return std::get<double>(at(name, ParameterType::real)); }
bool Parameters::boolean(const std::string& name) const { return std::get<bool>(at(name, ParameterType::boolean)); }
const std::string& Parameters::string(const std::string& name) const {
  return std::get<std::string>(at(name, ParameterType::string));
}

bool Parameters::given(const std::string& name) const {
  auto it = given_.find(name);
  return it != given_.end() && it->second;
}

bool Parameters::any_given() const {
  for (const auto& [name, set] : given_) {
    if (set) return true;
  }
  return false;
}

std::string Parameters::spec(const std::string& name) const {
  std::string arguments;
  for (const auto& [key, value] : values_) {
    if (!given(key)) continue;
    arguments += (arguments.empty() ? "" : ",") + key + "=" + format_value(value);
  }
  return arguments.empty() ? name : name + "(" + arguments + ")";
}

std::uint64_t memory_the_process_can_hold() {
  std::uint64_t bytes = std::numeric_limits<std::uint64_t>::max();
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page_size = sysconf(_SC_PAGESIZE);
  if (pages > 0 && page_size > 0) bytes = static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page_size);
  rlimit limit{};
  if (getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY) {
    bytes = std::min<std::uint64_t>(bytes, static_cast<std::uint64_t>(limit.rlim_cur));
  }
  return bytes;
}

void check_fits_in_memory(long double least_bytes, const std::string& what) {
  const std::uint64_t can_hold = memory_the_process_can_hold();
  if (least_bytes <= static_cast<long double>(can_hold)) return;
  char text[128];
  std::snprintf(text, sizeof text, " needs at least %.0Lf MiB, more than the %llu MiB this process can hold",
                least_bytes / (1 << 20), static_cast<unsigned long long>(can_hold >> 20));
  throw InputError(what + text + " (--max-memory, or the physical memory)");
}

}  // namespace plots
