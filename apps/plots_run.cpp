// plots-run: learn one registered environment's demonstration with one agent
// and report the result.
#include <cstdio>
#include <iostream>
#include <sstream>

#include <CLI/CLI.hpp>

#include "cli_common.h"
#include "plots/continuous/continuous.h"
#include "plots/plots.h"

namespace {

constexpr const char* kDescription =
    "Learn an open-loop action plan that reproduces a demonstrated observation sequence.\n\n"
    "Examples:\n"
    "  plots-run --env island --agent sketch\n"
    "  plots-run --env gem --agent bps --seed 7 --json\n"
    "  plots-run --env island --agent bps --demo my_island.json --max-episodes 500\n"
    "  plots-run --env arm --agent cobyla-sketch --tolerance 0.03 --plot arm.png\n"
    "  plots-run --list\n\n"
    "Exit codes: 0 learned; 1 not learned within budget, or no plan exists;\n"
    "            2 usage or input error; 3 environment contract violation or internal error.";

struct Options {
  std::string environment = "island";
  std::string agent = "bps";
  std::uint64_t seed = 1;
  std::uint64_t max_episodes = 100000;
  std::string demo_file;
  int hypotheses = 0;
  bool json = false;
  bool render = false;
  bool quiet = false;
  bool list = false;
  // Continuous environments only.
  double tolerance = 0.0;  // used only when --tolerance is given
  std::string plot_file;
};

// Draws the initial state and the state `plan` reaches, on a fresh
// environment of its own (never the runner's).
template <class Factory, class Plan>
void render_start_and_end(const Factory& make_environment, const Plan& plan, bool learned) {
  auto view = make_environment();
  view->reset();
  std::cout << "\ninitial state:\n" << view->render();
  for (const auto& action : plan) view->step(action);
  std::cout << "\nafter the " << (learned ? "plan" : "matched prefix") << ":\n" << view->render();
}

// One section of --list: each registered name with its description.
template <class Describe>
void print_section(const char* title, const std::vector<std::string>& names, const Describe& description_of) {
  std::printf("%s:\n", title);
  for (const auto& name : names) std::printf("  %-16s %s\n", name.c_str(), description_of(name).c_str());
}

void print_list(const plots::Registry& registry) {
  print_section("environments", registry.environment_names(),
                [&](const std::string& name) { return registry.environment(name).description; });
  print_section("agents", registry.agent_names(), [&](const std::string& name) { return registry.agent(name).description; });
  print_section("continuous environments", registry.continuous_environment_names(),
                [&](const std::string& name) { return registry.continuous_environment(name).description; });
  print_section("continuous learners", registry.continuous_learner_names(),
                [&](const std::string& name) { return registry.continuous_learner(name).description; });
}

void print_continuous_summary(const plots::ContinuousLearnResult& result, const std::string& demo_source) {
  std::printf("environment  %s (H = %zu, tolerance %g, demo %s)\n", result.environment.c_str(), result.horizon,
              result.tolerance, demo_source.c_str());
  std::printf("agent        %s (seed %llu)\n", result.agent.c_str(), static_cast<unsigned long long>(result.seed));
  std::printf("result       %s\n", plots::describe(result.outcome).c_str());
  std::printf("episodes     %llu\n", static_cast<unsigned long long>(result.episodes));
  std::printf("steps        %llu\n", static_cast<unsigned long long>(result.steps));
  std::printf("backtracks   %lld\n", result.backtracks);
  std::printf("wall time    %.3f s\n", result.wall_seconds);
  const char* label = result.learned() ? "plan" : "longest matched prefix";
  std::printf("%s (%zu actions: %s; distance to the demo):\n", label, result.plan.size(),
              plots::cli::join(result.action_names, ", ").c_str());
  for (std::size_t t = 0; t < result.plan.size(); ++t) {
    std::printf("  %3zu:", t);
    for (Eigen::Index i = 0; i < result.plan[t].size(); ++i) std::printf(" %8.4f", result.plan[t][i]);
    std::printf("   %.4f\n", result.distances[t]);
  }
}

// plots-run for a continuous environment: the same flags where they apply,
// plus --tolerance and --plot.
int run_continuous(const CLI::App& app, const Options& options, const plots::Registry& registry) {
  const plots::ContinuousEnvironmentEntry& environment = registry.continuous_environment(options.environment);
  // The discrete default agent means nothing here; without --agent take the
  // learner that uses the demo's structure.
  const std::string learner_name = app.count("--agent") ? options.agent : "cobyla-sketch";
  const plots::ContinuousLearnerEntry& learner_entry = registry.continuous_learner(learner_name);
  plots::ContinuousDemonstration demo = options.demo_file.empty()
                                            ? registry.default_continuous_demo(options.environment)
                                            : plots::load_continuous_demonstration(options.demo_file);
  if (demo.environment != options.environment) {
    throw plots::InputError(demo.source + ": field 'environment' is '" + demo.environment + "' but --env is '" +
                            options.environment + "'");
  }
  if (app.count("--tolerance")) {
    plots::check_tolerance(options.tolerance, "--tolerance");
    demo.tolerance = options.tolerance;
  }
  if (!options.plot_file.empty()) plots::check_path_figure_tools();
  const std::string demo_source = demo.source;
  const std::vector<plots::ContinuousObservation> demonstrated = demo.observations;
  const plots::SketchAnnotation structure = demo.structure;

  plots::ContinuousRunnerOptions runner_options;
  runner_options.seed = options.seed;
  runner_options.max_episodes = options.max_episodes;
  runner_options.record_curve = false;
  plots::ContinuousEpisodeRunner runner(environment.make, std::move(demo), runner_options);
  auto learner = learner_entry.make(plots::ContinuousLearnerConfig{});
  const plots::ContinuousLearnResult result = runner.learn(*learner, learner_name);

  if (!options.quiet) {
    if (options.json) {
      std::cout << plots::to_json(result) << "\n";
    } else {
      print_continuous_summary(result, demo_source);
    }
    if (options.render) render_start_and_end(environment.make, result.plan, result.learned());
  }
  if (!options.plot_file.empty()) {
    plots::PathFigure figure;
    figure.title = result.environment + ": demonstrated and learned end-effector paths (H = " +
                   std::to_string(result.horizon) + ")";
    figure.tolerance = result.tolerance;
    figure.structure = structure;
    figure.demonstrated = demonstrated;
    figure.learned_label = result.agent + ", seed " + std::to_string(result.seed) + ": " +
                           plots::describe(result.outcome) + " in " + std::to_string(result.episodes) + " episodes";
    figure.learned = result.observations;
    auto view = environment.make();
    view->reset();
    figure.scene_start = view->scene();
    for (const plots::ContinuousAction& action : result.plan) view->step(action);
    figure.scene_end = view->scene();
    plots::draw_path_figure(figure, options.plot_file);
    if (!options.quiet) std::cout << "figure       " << options.plot_file << "\n";
  }
  return result.learned() ? plots::cli::kLearned : plots::cli::kNotLearned;
}

void print_summary(const plots::LearnResult& result, const std::string& demo_source) {
  std::printf("environment  %s (H = %zu, demo %s)\n", result.environment.c_str(), result.horizon, demo_source.c_str());
  std::printf("agent        %s (seed %llu)\n", result.agent.c_str(), static_cast<unsigned long long>(result.seed));
  std::printf("result       %s\n", plots::describe(result.outcome).c_str());
  std::printf("episodes     %llu\n", static_cast<unsigned long long>(result.episodes));
  std::printf("steps        %llu\n", static_cast<unsigned long long>(result.steps));
  std::printf("backtracks   %lld\n", result.backtracks);
  std::printf("wall time    %.3f s\n", result.wall_seconds);
  const char* label = result.learned() ? "plan" : "longest matched prefix";
  std::printf("%s (%zu actions):\n ", label, result.plan.size());
  for (const auto& name : result.plan_names) std::printf(" %s", name.c_str());
  std::printf("\n");
}

int run(int argc, char** argv) {
  CLI::App app{kDescription, "plots-run"};
  Options options;
  app.add_option("--env", options.environment, "registered environment (see --list)")->capture_default_str();
  app.add_option("--agent", options.agent, "registered agent (see --list)")->capture_default_str();
  app.add_option("--seed", options.seed, "seed of the agent's random choices")->capture_default_str();
  app.add_option("--max-episodes", options.max_episodes, "episode budget")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--demo", options.demo_file, "demonstration JSON file (default: the environment's committed demo)");
  app.add_option("--hypotheses", options.hypotheses, "active hypotheses N1 for hypothesis-tracking agents (0 = default)")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--json", options.json, "print the result as JSON");
  app.add_flag("--render", options.render, "draw the initial state and the state the plan reaches");
  app.add_flag("--quiet", options.quiet, "print nothing; the exit code tells the outcome");
  app.add_flag("--list", options.list, "list registered environments and agents, then exit");
  app.add_option("--tolerance", options.tolerance,
                 "continuous environments: l2 distance within which a step matches (default: the demo's)");
  app.add_option("--plot", options.plot_file,
                 "continuous environments: draw the demonstrated and learned paths into this PNG file");

  if (auto stop = plots::cli::parse_command_line(app, argc, argv)) return *stop;

  const plots::Registry& registry = plots::Registry::builtin();
  if (options.list) {
    print_list(registry);
    return plots::cli::kLearned;
  }

  if (registry.has_continuous_environment(options.environment)) return run_continuous(app, options, registry);
  if (app.count("--tolerance") || !options.plot_file.empty()) {
    throw plots::InputError("--tolerance and --plot apply to continuous environments (" +
                            plots::cli::join(registry.continuous_environment_names()) + "); '" + options.environment +
                            "' is discrete");
  }
  try {
    registry.environment(options.environment);
  } catch (const plots::InputError& e) {
    throw plots::InputError(std::string(e.what()) + "; continuous environments: " +
                            plots::cli::join(registry.continuous_environment_names()));
  }
  const plots::EnvironmentEntry& environment = registry.environment(options.environment);
  const plots::AgentEntry& agent_entry = registry.agent(options.agent);
  plots::Demonstration demo = options.demo_file.empty() ? registry.default_demo(options.environment)
                                                        : plots::load_demonstration(options.demo_file);
  if (demo.environment != options.environment) {
    throw plots::InputError(demo.source + ": field 'environment' is '" + demo.environment + "' but --env is '" +
                            options.environment + "'");
  }
  const std::string demo_source = demo.source;

  plots::RunnerOptions runner_options;
  runner_options.seed = options.seed;
  runner_options.max_episodes = options.max_episodes;
  runner_options.record_curve = false;
  plots::EpisodeRunner runner(environment.make, std::move(demo), runner_options);

  plots::AgentConfig config;
  config.hypotheses = options.hypotheses;
  auto agent = agent_entry.make(config);
  plots::LearnResult result = runner.learn(*agent, options.agent);

  if (!options.quiet) {
    if (options.json) {
      std::cout << plots::to_json(result) << "\n";
    } else {
      print_summary(result, demo_source);
    }
    if (options.render) render_start_and_end(environment.make, result.plan, result.learned());
  }
  return result.learned() ? plots::cli::kLearned : plots::cli::kNotLearned;
}

}  // namespace

int main(int argc, char** argv) {
  return plots::cli::run_guarded("plots-run", [&] { return run(argc, argv); });
}
