// A user's continuous simulator: a slider moved by a bounded force, learned
// with the registered COBYLA agent through the public headers.
#include <iostream>

#include <plots/continuous/continuous.h>

namespace {

class Slider final : public plots::ContinuousEnvironment {
 public:
  plots::ActionBounds action_bounds() const override {
    return {Eigen::VectorXd::Constant(1, -1.0), Eigen::VectorXd::Constant(1, 1.0)};
  }
  std::size_t observation_dimension() const override { return 1; }
  plots::ContinuousObservation reset() override {
    position_ = 0.0;
    return Eigen::VectorXd::Constant(1, position_);
  }
  std::string render() const override { return "slider at " + std::to_string(position_) + "\n"; }

 protected:
  plots::ContinuousObservation apply(const plots::ContinuousAction& action) override {
    position_ += 0.5 * action[0];
    return Eigen::VectorXd::Constant(1, position_);
  }

 private:
  double position_ = 0.0;
};

plots::ContinuousAction force(double value) { return Eigen::VectorXd::Constant(1, value); }

}  // namespace

int main() {
  const plots::ContinuousEnvironmentFactory make = [] { return std::make_unique<Slider>(); };
  const plots::ConformanceReport report = plots::check_continuous_environment(make);
  if (!report.passed()) {
    std::cerr << report.text();
    return 1;
  }
  Slider expert;
  const plots::ContinuousDemonstration demo = plots::record_continuous_demonstration(
      "slider", expert, {force(0.8), force(-0.4), force(0.6)}, /*tolerance=*/0.01, {});
  plots::ContinuousEpisodeRunner runner(make, demo);
  auto agent = plots::continuous_section(plots::builtin_with_continuous()).agent("cobyla").make_default();
  const plots::ContinuousLearnResult result = runner.learn(*agent, "cobyla");
  std::cout << plots::to_json(result) << "\n";
  if (!result.learned()) return 1;
  std::cout << "continuous consumer learned the slider in " << result.episodes << " episodes\n";
  return 0;
}
