// Internal (docs/developer-guide.md, "Public and internal"): machinery of the
// library, not exported and not a stable API. plots/internal/ is installed
// because public classes hold some of it as members.
// Hyperparameters by name. Each neural agent keeps its settings in a plain
// struct with documented defaults; a HyperparameterTable names every field
// of it, with a description and the range a value must lie in, so that a
// tool can list the settings an agent takes and set any of them from text
// (`--agent 'gail(learning_rate=0.001)'`) without a switch over names.
// Every value travels as a double: integer and boolean fields must receive a
// whole number (booleans 0 or 1).
#pragma once

#include <cmath>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "plots/errors.h"

namespace plots::neural {

// (name, value) assignments, applied in order.
using HyperparameterValues = std::vector<std::pair<std::string, double>>;

template <typename Parameters>
class HyperparameterTable {
 public:
  using Field = std::variant<double Parameters::*, int Parameters::*, bool Parameters::*>;

  struct Entry {
    std::string name;
    std::string description;
    Field field;
    double minimum;  // inclusive bounds
    double maximum;
  };

  explicit HyperparameterTable(std::vector<Entry> entries) : entries_(std::move(entries)) {}

  const std::vector<Entry>& entries() const { return entries_; }

  const Entry* find(const std::string& name) const {
    for (const Entry& entry : entries_) {
      if (entry.name == name) return &entry;
    }
    return nullptr;
  }

  // Throws InputError, prefixed with `where`, unless `name` is a field of
  // the table (the message lists them) and `value` fits it.
  void check(const std::string& name, double value, const std::string& where) const {
    const Entry* entry = find(name);
    if (!entry) {
      std::string known;
      for (const Entry& e : entries_) known += (known.empty() ? "" : ", ") + e.name;
      throw InputError(where + ": no hyperparameter '" + name + "'; the known ones are " + known);
    }
    const bool whole = !std::holds_alternative<double Parameters::*>(entry->field);
    if (!std::isfinite(value) || (whole && value != std::floor(value))) {
      throw InputError(where + ": hyperparameter '" + name + "' needs " + (whole ? "a whole number" : "a finite number") +
                       ", not " + format(value));
    }
    if (value < entry->minimum || value > entry->maximum) {
      throw InputError(where + ": hyperparameter '" + name + "' = " + format(value) + " is outside [" +
                       format(entry->minimum) + ", " + format(entry->maximum) + "]");
    }
  }

  // check(), then stores `value` in the field.
  void set(Parameters& parameters, const std::string& name, double value, const std::string& where) const {
    check(name, value, where);
    std::visit(
        [&](auto member) {
          using FieldType = std::remove_reference_t<decltype(parameters.*member)>;
          parameters.*member = static_cast<FieldType>(value);
        },
        find(name)->field);
  }

  double get(const Parameters& parameters, const Entry& entry) const {
    return std::visit([&](auto member) { return static_cast<double>(parameters.*member); }, entry.field);
  }

  // check() for every assignment, so that a bad one fails before any run.
  void check_all(const HyperparameterValues& values, const std::string& where) const {
    for (const auto& [name, value] : values) check(name, value, where);
  }

  void set_all(Parameters& parameters, const HyperparameterValues& values, const std::string& where) const {
    for (const auto& [name, value] : values) set(parameters, name, value, where);
  }

 private:
  static std::string format(double value) {
    std::ostringstream text;
    text << value;
    return text.str();
  }

  std::vector<Entry> entries_;
};

}  // namespace plots::neural
