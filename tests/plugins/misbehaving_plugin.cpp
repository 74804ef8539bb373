// A plugin whose environments misbehave the way a user's simulator can, for
// the tools' tests (tests/apps/plots_tools_robustness_test.cpp): a factory
// that returns a null pointer, a step that throws something that is not a
// std::exception, and a description full of terminal escape codes. Each has
// a sound demonstration, recorded from a well-behaved counter.
#include <plots/plots.h>

namespace {

class Counter : public plots::Environment {
 public:
  int num_actions() const override { return 2; }
  std::string action_name(plots::Action a) const override { return a == 0 ? "stay" : "up"; }
  std::size_t observation_size() const override { return 1; }
  plots::Observation reset() override {
    value_ = 0;
    return {value_};
  }
  std::string render() const override { return "at " + std::to_string(value_) + "\n"; }

 protected:
  plots::Observation apply(plots::Action a) override {
    value_ += a;
    return {value_};
  }

 private:
  int value_ = 0;
};

// Throws a plain int from its first step, as C code or a careless `throw`
// might.
class ThrowsInt final : public Counter {
 protected:
  plots::Observation apply(plots::Action) override { throw 42; }
};

plots::Demonstration counter_demo(const std::string& name) {
  Counter expert;
  return plots::record_demonstration(name, expert, std::vector<plots::Action>{1, 0, 1}, {});
}

void add(plots::Registry& registry, const std::string& name, const std::string& description,
         plots::EnvironmentFactory make) {
  plots::EnvironmentEntry entry;
  entry.name = name;
  entry.description = description;
  entry.make = std::move(make);
  entry.record_demo = [name] { return counter_demo(name); };
  entry.is_fixture = true;
  registry.add(std::move(entry));
}

void register_misbehaving(plots::Registry& registry, const plots::PluginContext&) {
  add(registry, "null-factory", "its factory returns a null pointer",
      []() -> std::unique_ptr<plots::Environment> { return nullptr; });
  add(registry, "throws-int", "its step throws an int", [] { return std::make_unique<ThrowsInt>(); });
  add(registry, "escape-description", "\x1b[2J\x1b]0;owned\x07red \xc2\x9b" "31m text",
      [] { return std::make_unique<Counter>(); });
}

}  // namespace

PLOTS_PLUGIN(register_misbehaving)
