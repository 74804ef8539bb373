// A plugin that adds one environment (a counter with its demo recorded on
// the fly, so it needs no file) and one agent.
#include <plots/plots.h>

namespace {

class Counter final : public plots::Environment {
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

void register_good(plots::Registry& registry, const plots::PluginContext& context) {
  plots::EnvironmentEntry entry;
  entry.name = "plugin-counter";
  entry.description = "a counter from " + context.path;
  entry.make = [] { return std::make_unique<Counter>(); };
  entry.record_demo = [] {
    Counter expert;
    return plots::record_demonstration("plugin-counter", expert, std::vector<plots::Action>{1, 1, 0, 1}, {});
  };
  entry.is_fixture = true;
  registry.add(std::move(entry));
  registry.add(plots::AgentEntry{"plugin-bps", "BPS under another name",
                                 [](const plots::Parameters&) { return std::make_unique<plots::PlanSearchAgent>(); },
                                 {}, {}, std::nullopt});
}

}  // namespace

PLOTS_PLUGIN(register_good)
