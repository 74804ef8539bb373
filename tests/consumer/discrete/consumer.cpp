// A user's own simulator: a counter that must be driven up and down in a
// given pattern. Only the public headers of the core are used: the
// environment contract is checked, the demo is recorded from labelled
// blocks (which gives its sketch and alignment), and the registry's
// PLOTS-Sketch learns it.
#include <iostream>

#include <plots/plots.h>

namespace {

class Counter final : public plots::Environment {
 public:
  int num_actions() const override { return 3; }
  std::string action_name(plots::Action a) const override { return a == 0 ? "down" : a == 1 ? "stay" : "up"; }
  std::size_t observation_size() const override { return 1; }
  plots::Observation reset() override {
    value_ = 0;
    return {value_};
  }
  std::string render() const override { return "counter at " + std::to_string(value_) + "\n"; }

 protected:
  plots::Observation apply(plots::Action a) override {
    value_ += a - 1;
    return {value_};
  }

 private:
  int value_ = 0;
};

}  // namespace

int main() {
  const plots::EnvironmentFactory make = [] { return std::make_unique<Counter>(); };
  const plots::ConformanceReport report = plots::check_environment(make);
  if (!report.passed()) {
    std::cerr << report.text();
    return 1;
  }

  Counter expert;
  const std::vector<plots::ExpertBlock> blocks = {{"climb", {2, 2}}, {"dip", {0}}, {"climb", {2, 2}}, {"dip", {0}}};
  const plots::Demonstration demo = plots::record_demonstration("counter", expert, blocks);
  plots::EpisodeRunner runner(make, demo);
  const plots::AgentChoice sketch = plots::Registry::builtin().choose_agent("sketch(hypotheses=4)");
  auto agent = sketch.make();
  const plots::LearnResult result = runner.learn(*agent, sketch.name);
  std::cout << plots::to_json(result) << "\n";
  const std::vector<plots::Action> pattern = {2, 2, 0, 2, 2, 0};
  if (!result.learned() || result.plan != pattern) return 1;
  std::cout << "consumer learned the counter pattern in " << result.episodes << " episodes\n";
  return 0;
}
