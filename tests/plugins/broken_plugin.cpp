// A plugin whose environment breaks the contract: reset() forgets to clear
// one variable, so a plan replayed after reset differs from a fresh run.
#include <plots/plots.h>

namespace {

class LeakyReset final : public plots::Environment {
 public:
  int num_actions() const override { return 2; }
  std::string action_name(plots::Action a) const override { return a == 0 ? "a" : "b"; }
  std::size_t observation_size() const override { return 1; }
  plots::Observation reset() override {
    position_ = 0;  // `pushes_` is left as it was
    return {position_};
  }
  std::string render() const override { return "at " + std::to_string(position_) + "\n"; }

 protected:
  plots::Observation apply(plots::Action a) override {
    if (a == 1) ++pushes_;
    position_ += a + (pushes_ > 3 ? 1 : 0);
    return {position_};
  }

 private:
  int position_ = 0;
  int pushes_ = 0;
};

void register_broken(plots::Registry& registry, const plots::PluginContext&) {
  plots::EnvironmentEntry entry;
  entry.name = "leaky-reset";
  entry.description = "an environment whose reset() leaves state behind";
  entry.make = [] { return std::make_unique<LeakyReset>(); };
  entry.record_demo = [] {
    LeakyReset expert;
    return plots::record_demonstration("leaky-reset", expert, std::vector<plots::Action>{1, 0}, {});
  };
  registry.add(std::move(entry));
}

}  // namespace

PLOTS_PLUGIN(register_broken)
