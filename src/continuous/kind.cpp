// The continuous kind (plots/continuous/learn.h): how plots::learn, the
// benchmark engine and the listings reach the continuous section's entries.
#include <algorithm>

#include "detail/printf_text.h"
#include "detail/registry_support.h"
#include "plots/continuous/conformance.h"
#include "plots/continuous/learn.h"
#include "plots/continuous/registry.h"

namespace plots {

namespace {

using detail::printf_text;

std::string joined(const std::vector<std::string>& names, const std::string& separator) {
  std::string text;
  for (const auto& name : names) text += (text.empty() ? "" : separator) + name;
  return text;
}

class ContinuousPrepared final : public PreparedEnvironment {
 public:
  ContinuousPrepared(const ContinuousSection& section, ContinuousEnvironmentChoice choice, ContinuousDemonstration demo)
      : section_(section), choice_(std::move(choice)), demo_(std::move(demo)) {}

  // Real-valued actions: no finite count, so no information bound.
  std::optional<int> action_count() const override { return std::nullopt; }

  std::unique_ptr<LearnedRun> learn(const std::string& agent_spec, const AgentArguments& agent_arguments,
                                    const RunnerOptions& options, EnvironmentWatch* /*watch*/) const override {
    const ContinuousAgentChoice agent =
        section_.choose_agent(agent_spec.empty() ? default_agent_for(demo_) : agent_spec, agent_arguments);
    ContinuousEpisodeRunner runner(choice_.make, demo_, options);
    auto learner = agent.make();
    auto run = std::make_unique<ContinuousRun>();
    run->result = runner.learn(*learner, agent.name);
    run->result.environment_parameters = choice_.parameters;
    run->result.agent_parameters = agent.parameters;
    run->demo = demo_;
    run->demo_origin = demo_origin;
    run->make = choice_.make;
    return run;
  }

  // The continuous conformance checks run in this process: isolation is
  // for the discrete kind's plugin environments.
  ConformanceReport check(const std::optional<IsolationOptions>& /*isolation*/) const override {
    return check_continuous_environment(choice_.make, &demo_);
  }

 private:
  const ContinuousSection& section_;
  ContinuousEnvironmentChoice choice_;
  ContinuousDemonstration demo_;
};

class Continuous final : public EnvironmentKind {
 public:
  std::string name() const override { return ContinuousSection::kKind; }

  std::vector<ListedEntry> environments(const Registry& registry) const override {
    const ContinuousSection& section = continuous_section(registry);
    std::vector<ListedEntry> listed;
    for (const std::string& name : section.environment_names()) {
      const ContinuousEnvironmentEntry& entry = section.environment(name);
      listed.push_back({name, entry.description, entry.parameters, std::nullopt, false});
    }
    return listed;
  }

  std::vector<ListedEntry> agents(const Registry& registry) const override {
    const ContinuousSection& section = continuous_section(registry);
    std::vector<ListedEntry> listed;
    for (const std::string& name : section.agent_names()) {
      const ContinuousAgentEntry& entry = section.agent(name);
      listed.push_back({name, entry.description, entry.parameters, entry.reads, static_cast<bool>(entry.reads_with)});
    }
    return listed;
  }

  AgentProfile agent(const Registry& registry, const std::string& spec, const AgentArguments& extra) const override {
    const ContinuousSection& section = continuous_section(registry);
    const ContinuousAgentChoice choice = section.choose_agent(spec, extra);
    return profile_of(choice, ContinuousSection::kKind, section.agent(choice.name).family);
  }

  std::unique_ptr<PreparedEnvironment> prepare(const Registry& registry, const std::string& spec,
                                               const std::string& demo_file, std::optional<double> tolerance,
                                               const std::string& environment_role) const override {
    const ContinuousSection& section = continuous_section(registry);
    ContinuousEnvironmentChoice choice = section.choose_environment(spec);
    auto [demo, origin] = detail::choose_demo(
        choice, demo_file, [](const std::string& path) { return load_continuous_demonstration(path); }, environment_role);
    if (tolerance) {
      check_tolerance(*tolerance, "tolerance");
      demo.tolerance = *tolerance;
    }
    auto prepared = std::make_unique<ContinuousPrepared>(section, choice, demo);
    prepared->kind = ContinuousSection::kKind;
    prepared->name = choice.name;
    prepared->parameters = choice.parameters;
    prepared->horizon = demo.horizon();
    prepared->demo_source = demo.source;
    prepared->demo_sha256 = continuous_demonstration_sha256(demo);
    prepared->structure = demo.structure;
    prepared->demo_origin = origin;
    return prepared;
  }
};

}  // namespace

const EnvironmentKind& continuous_kind() {
  static const Continuous kind;
  return kind;
}

const EnvironmentKind* ContinuousSection::learning_kind() const { return &continuous_kind(); }

std::string ContinuousRun::kind() const { return ContinuousSection::kKind; }

std::string ContinuousRun::summary() const {
  std::string text = printf_text("environment  %s (H = %zu, tolerance %g, demo %s)\n",
                                 result.environment_parameters.spec(result.environment).c_str(), result.horizon,
                                 result.tolerance, result.demo_source.c_str());
  text += report_lines(result);
  const char* label = result.learned() ? "plan" : "longest matched prefix";
  text += printf_text("%s (%zu actions: %s; distance to the demo):\n", label, result.plan.size(),
                    joined(result.action_names, ", ").c_str());
  for (std::size_t t = 0; t < result.plan.size(); ++t) {
    text += printf_text("  %3zu:", t);
    for (Eigen::Index i = 0; i < result.plan[t].size(); ++i) text += printf_text(" %8.4f", result.plan[t][i]);
    text += printf_text("   %.4f\n", result.distances[t]);
  }
  return text;
}

std::string ContinuousRun::render() const {
  auto view = make();
  view->reset();
  std::string text = "\ninitial state:\n" + view->render();
  for (const ContinuousAction& action : result.plan) view->step(action);
  return text + "\nafter the " + (result.learned() ? "plan" : "matched prefix") + ":\n" + view->render();
}

}  // namespace plots
