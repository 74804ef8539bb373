#include "plots/learn.h"

#include <algorithm>

#include "detail/printf_text.h"
#include "detail/registry_support.h"

namespace plots {

namespace {

using detail::printf_text;

class DiscretePrepared final : public PreparedEnvironment {
 public:
  DiscretePrepared(const Registry& registry, EnvironmentChoice choice, Demonstration demo)
      : registry_(registry), choice_(std::move(choice)), demo_(std::move(demo)) {}

  std::optional<int> action_count() const override { return choice_.make()->num_actions(); }

  std::unique_ptr<LearnedRun> learn(const std::string& agent_spec, const AgentArguments& agent_arguments,
                                    const RunnerOptions& options, EnvironmentWatch* watch) const override {
    const AgentChoice agent = registry_.choose_agent(agent_spec.empty() ? default_agent_for(demo_) : agent_spec,
                                                     agent_arguments);
    EpisodeRunner runner(choice_.make, demo_, options);
    runner.set_watch(watch);
    auto learner = agent.make();
    auto run = std::make_unique<DiscreteRun>();
    run->result = runner.learn(*learner, agent.name);
    run->result.environment_parameters = choice_.parameters;
    run->result.agent_parameters = agent.parameters;
    run->demo_origin = demo_origin;
    run->make = choice_.make;
    return run;
  }

  ConformanceReport check(const std::optional<IsolationOptions>& isolation) const override {
    return isolation ? check_environment_isolated(choice_.make, &demo_, {}, *isolation)
                     : check_environment(choice_.make, &demo_);
  }

 private:
  const Registry& registry_;
  EnvironmentChoice choice_;
  Demonstration demo_;
};

class Discrete final : public EnvironmentKind {
 public:
  std::string name() const override { return Registry::kDiscrete; }

  std::vector<ListedEntry> environments(const Registry& registry) const override {
    std::vector<ListedEntry> listed;
    for (const std::string& name : registry.environment_names()) {
      const EnvironmentEntry& entry = registry.environment(name);
      listed.push_back({name, entry.description, entry.parameters, std::nullopt, false});
    }
    return listed;
  }

  std::vector<ListedEntry> agents(const Registry& registry) const override {
    std::vector<ListedEntry> listed;
    for (const std::string& name : registry.agent_names()) {
      const AgentEntry& entry = registry.agent(name);
      listed.push_back({name, entry.description, entry.parameters, entry.reads, static_cast<bool>(entry.reads_with)});
    }
    return listed;
  }

  AgentProfile agent(const Registry& registry, const std::string& spec, const AgentArguments& extra) const override {
    const AgentChoice choice = registry.choose_agent(spec, extra);
    return profile_of(choice, Registry::kDiscrete, registry.agent(choice.name).family);
  }

  std::unique_ptr<PreparedEnvironment> prepare(const Registry& registry, const std::string& spec,
                                               const std::string& demo_file, std::optional<double> tolerance,
                                               const std::string& environment_role) const override {
    EnvironmentChoice choice = registry.choose_environment(spec);
    if (tolerance) {
      throw InputError("tolerance: environment " + plots::quoted(choice.name) +
                       " is discrete; only continuous environments match within a tolerance");
    }
    auto [demo, origin] = detail::choose_demo(
        choice, demo_file, [](const std::string& path) { return load_demonstration(path); }, environment_role);
    auto prepared = std::make_unique<DiscretePrepared>(registry, choice, demo);
    prepared->kind = Registry::kDiscrete;
    prepared->name = choice.name;
    prepared->parameters = choice.parameters;
    prepared->horizon = demo.horizon();
    prepared->demo_source = demo.source;
    prepared->demo_sha256 = demonstration_sha256(demo);
    prepared->structure = demo.structure;
    prepared->demo_origin = origin;
    prepared->table1 = registry.environment(choice.name).table1;
    return prepared;
  }
};

}  // namespace

const EnvironmentKind& discrete_kind() {
  static const Discrete kind;
  return kind;
}

std::vector<const EnvironmentKind*> learning_kinds(const Registry& registry) {
  std::vector<const EnvironmentKind*> kinds{&discrete_kind()};
  for (const std::string& kind : registry.section_kinds()) {
    if (const EnvironmentKind* learned = registry.section(kind)->learning_kind()) kinds.push_back(learned);
  }
  return kinds;
}

namespace {

const EnvironmentKind& kind_named(const Registry& registry, const std::string& kind, const std::string& what) {
  if (kind == Registry::kDiscrete) return discrete_kind();
  const RegistrySection* section = registry.section(kind);
  if (const EnvironmentKind* learned = section ? section->learning_kind() : nullptr) return *learned;
  throw InputError(what + " is of kind " + plots::quoted(kind) + ", which nothing here can learn");
}

}  // namespace

const EnvironmentKind& kind_of_environment(const Registry& registry, const std::string& spec) {
  const std::string name = parse_spec(spec, "environment").name;
  const std::optional<std::string> kind = registry.environment_kind(name);
  if (!kind) throw InputError("unknown environment " + plots::quoted(name) + "; " + registry.list_environments());
  return kind_named(registry, *kind, "environment " + plots::quoted(name));
}

AgentProfile agent_profile(const Registry& registry, const std::string& spec) {
  const std::string name = parse_spec(spec, "agent").name;
  const std::optional<std::string> kind = registry.agent_kind(name);
  if (!kind) return discrete_kind().agent(registry, spec);  // the registry's message for an unknown agent
  return kind_named(registry, *kind, "agent " + plots::quoted(name)).agent(registry, spec);
}

std::unique_ptr<LearnedRun> learn(const Registry& registry, const LearnRequest& request) {
  const EnvironmentKind& kind = kind_of_environment(registry, request.environment);
  if (!request.agent.empty()) kind.agent(registry, request.agent, request.agent_arguments);
  const std::unique_ptr<PreparedEnvironment> prepared =
      kind.prepare(registry, request.environment, request.demo_file, request.tolerance, request.environment_role);
  return prepared->learn(request.agent, request.agent_arguments, request.runner);
}

std::string report_lines(const RunReport& report) {
  std::string text;
  text += printf_text("agent        %s (seed %llu)\n", report.agent_parameters.spec(report.agent).c_str(),
                    static_cast<unsigned long long>(report.seed));
  text += printf_text("result       %s\n", describe(report.outcome).c_str());
  text += printf_text("episodes     %llu\n", static_cast<unsigned long long>(report.episodes));
  text += printf_text("steps        %llu\n", static_cast<unsigned long long>(report.steps));
  // The simulator's work, beside the paper's count: prefixes restored from
  // a snapshot are not simulated again, verification replays are.
  text += printf_text("simulated    %llu steps\n", static_cast<unsigned long long>(report.simulator_steps));
  text += printf_text("backtracks   %lld\n", report.backtracks);
  text += printf_text("wall time    %.3f s\n", report.wall_seconds);
  return text;
}

std::string DiscreteRun::summary() const {
  std::string text = printf_text("environment  %s (H = %zu, demo %s)\n",
                               result.environment_parameters.spec(result.environment).c_str(), result.horizon,
                               result.demo_source.c_str());
  text += report_lines(result);
  const char* label = result.learned() ? "plan" : "longest matched prefix";
  text += printf_text("%s (%zu actions):\n ", label, result.plan.size());
  // A long procedure's plan (10^5 actions) would flood the terminal; the
  // whole plan is in --json and --save-plan.
  constexpr std::size_t kMostActionsPrinted = 500;
  const std::size_t printed = std::min(result.plan_names.size(), kMostActionsPrinted);
  for (std::size_t i = 0; i < printed; ++i) text += " " + result.plan_names[i];
  if (printed < result.plan_names.size()) {
    text += printf_text(" ... and %zu more (--save-plan FILE or --json prints them all)", result.plan_names.size() - printed);
  }
  return text + "\n";
}

std::string DiscreteRun::render() const {
  auto view = make();
  view->reset();
  std::string text = "\ninitial state:\n" + view->render();
  for (const Action action : result.plan) view->step(action);
  return text + "\nafter the " + (result.learned() ? "plan" : "matched prefix") + ":\n" + view->render();
}

}  // namespace plots
