// A user's own simulator: a counter that must be driven up and down in a
// given pattern. Only the public headers are used.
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
  Counter expert;
  const std::vector<plots::Action> pattern = {2, 2, 1, 0, 2, 2, 2, 0};
  plots::Demonstration demo = plots::record_demonstration("counter", expert, pattern, {});
  plots::EpisodeRunner runner([] { return std::make_unique<Counter>(); }, demo);
  plots::PlanSearchAgent bps;
  const plots::LearnResult result = runner.learn(bps, "bps");
  std::cout << plots::to_json(result) << "\n";
  if (!result.learned() || result.plan != pattern) return 1;
  std::cout << "consumer learned the counter pattern in " << result.episodes << " episodes\n";
  return 0;
}
