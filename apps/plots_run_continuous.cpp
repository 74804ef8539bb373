// plots-run on a continuous environment: the same flags where they apply,
// plus --tolerance and --plot; and --replay of a continuous plan file.
#include <cstdio>
#include <iostream>
#include <optional>

#include "plot_scripts.h"
#include "plots/continuous/conformance.h"
#include "plots/continuous/figure.h"
#include "plots/continuous/plan_file.h"
#include "plots/continuous/registry.h"
#include "plots/continuous/runner.h"
#include "plots_run.h"

namespace plots::cli {

namespace {

// The demo a continuous run uses, and where it came from: `demo_file`, or
// the demo the environment's spec chooses (the committed one for the
// defaults, the expert's recording for other values).
struct ChosenContinuousDemo {
  ContinuousDemonstration demo;
  DemoOrigin origin = DemoOrigin::committed;
};

ChosenContinuousDemo choose_continuous_demo(const ContinuousEnvironmentChoice& environment,
                                            const std::string& demo_file) {
  ChosenContinuousDemo chosen;
  if (demo_file.empty()) {
    chosen.demo = environment.demo();
    chosen.origin = environment.demo_origin;
  } else {
    chosen.demo = load_continuous_demonstration(demo_file);
    chosen.origin = DemoOrigin::file;
  }
  if (chosen.demo.environment != environment.name) {
    throw InputError(chosen.demo.source + ": field 'environment' is " + quote_input(chosen.demo.environment) +
                     " but --env is " + quote_input(environment.name));
  }
  return chosen;
}

void print_continuous_summary(const ContinuousLearnResult& result) {
  std::printf("environment  %s (H = %zu, tolerance %g, demo %s)\n",
              result.environment_parameters.spec(result.environment).c_str(), result.horizon, result.tolerance,
              result.demo_source.c_str());
  print_report_lines(result);
  const char* label = result.learned() ? "plan" : "longest matched prefix";
  std::printf("%s (%zu actions: %s; distance to the demo):\n", label, result.plan.size(),
              join(result.action_names, ", ").c_str());
  for (std::size_t t = 0; t < result.plan.size(); ++t) {
    std::printf("  %3zu:", t);
    for (Eigen::Index i = 0; i < result.plan[t].size(); ++i) std::printf(" %8.4f", result.plan[t][i]);
    std::printf("   %.4f\n", result.distances[t]);
  }
}

PathFigure path_figure(const ContinuousLearnResult& result, const ContinuousDemonstration& demo,
                       const ContinuousEnvironmentFactory& make) {
  PathFigure figure;
  figure.title = result.environment_parameters.spec(result.environment) +
                 ": demonstrated and learned end-effector paths (H = " + std::to_string(result.horizon) + ")";
  figure.tolerance = result.tolerance;
  figure.structure = demo.structure;
  figure.demonstrated = demo.observations;
  figure.learned_label = result.agent + ", seed " + std::to_string(result.seed) + ": " + describe(result.outcome) +
                         " in " + std::to_string(result.episodes) + " episodes";
  figure.learned = result.observations;
  auto view = make();
  view->reset();
  figure.scene_start = view->scene();
  for (const ContinuousAction& action : result.plan) view->step(action);
  figure.scene_end = view->scene();
  return figure;
}

}  // namespace

int run_continuous(const RunOptions& options, const Registry& registry) {
  const ContinuousSection& section = continuous_section(registry);
  const ContinuousEnvironmentChoice environment = section.choose_environment(options.environment);
  // As for a discrete environment: a named agent is checked before the demo
  // is read, the default depends on what the demo carries.
  std::optional<ContinuousAgentChoice> named_agent;
  if (options.agent_given) named_agent = section.choose_agent(options.agent, options.agent_arguments);
  check_writable(options.save_plan, "--save-plan");
  ChosenContinuousDemo chosen = choose_continuous_demo(environment, options.demo_file);
  ContinuousDemonstration& demo = chosen.demo;
  const ContinuousAgentChoice agent =
      named_agent ? *named_agent : section.choose_agent(default_agent_for(demo), options.agent_arguments);
  if (options.tolerance_given) {
    check_tolerance(options.tolerance, "--tolerance");
    demo.tolerance = options.tolerance;
  }
  std::optional<PlotScript> plotter;
  if (!options.plot_file.empty()) {
    check_png_output(options.plot_file, "--plot");
    plotter.emplace("plot_arm.py");
  }
  const ContinuousDemonstration demonstrated = demo;

  TerminalProgress progress;
  StopToken stop;
  StopOnSignal signals(stop, "plots-run");
  ContinuousEpisodeRunner runner(environment.make, std::move(demo), runner_options(options, progress, stop));
  auto learner = agent.make();
  ContinuousLearnResult result = runner.learn(*learner, agent.name);
  progress.clear();
  result.environment_parameters = environment.parameters;
  result.agent_parameters = agent.parameters;

  print_result(options, result, environment.make, print_continuous_summary);
  if (plotter) {
    // The figure's data lives beside the picture only while it is drawn.
    plotter->draw(path_figure_json(path_figure(result, demonstrated, environment.make)), "", options.plot_file);
    if (!options.quiet && !options.json && !options.json_line) std::cout << "figure       " << options.plot_file << "\n";
  }
  if (!options.save_plan.empty()) save_learned_plan(options, result, plan_file_of(result, chosen.origin));
  return result.learned() ? kLearned : kNotLearned;
}

int check_continuous(const RunOptions& options, const Registry& registry) {
  const ContinuousEnvironmentChoice environment = continuous_section(registry).choose_environment(options.environment);
  const ContinuousDemonstration demo = choose_continuous_demo(environment, options.demo_file).demo;
  return print_conformance(options, environment.spec(), demo.source,
                           check_continuous_environment(environment.make, &demo));
}

int replay_continuous(const std::string& path, const PlanFile& plan, const RunOptions& options,
                      const Registry& registry) {
  const ContinuousPlanReplay replay = replay_continuous_plan_file(plan, registry, options.demo_file, path);
  if (!options.quiet) {
    std::printf("plan         %s (%zu actions, agent %s, seed %llu)\n", path.c_str(), plan.length(),
                plan.agent_spec.c_str(), static_cast<unsigned long long>(plan.seed));
    std::printf("environment  %s (H = %zu, tolerance %g, demo %s)\n", replay.environment.spec().c_str(),
                replay.demo.horizon(), plan.tolerance, replay.demo.source.c_str());
    std::printf("replay       %s\n", replay.report.text().c_str());
  }
  return replay.report.reproduced ? kLearned : kNotLearned;
}

}  // namespace plots::cli
