// plots-run: learn one registered environment's demonstration with one agent
// and report the result; or list the registry (--list), check an
// environment's contract (--check), or replay a saved plan (--replay).
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <stdexcept>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "plots/conformance.h"
#include "plots/continuous/registry.h"
#include "plots/episode_runner.h"
#include "plots/learn.h"
#include "plots/plan_file.h"
#include "plots/run_report.h"
#include "plots_run.h"

namespace plots::cli {

namespace {

constexpr const char* kDescription =
    "Learn an open-loop action plan that reproduces a demonstrated observation sequence.\n\n"
    "Examples:\n"
    "  plots-run --env island --agent sketch\n"
    "  plots-run --env gem --agent bps --seed 7 --json\n"
    "  plots-run --env 'chain(horizon=1000,actions=5)' --agent bps\n"
    "  plots-run --env island --agent 'sketch(hypotheses=4)' --save-plan island.plan.json\n"
    "  plots-run --replay island.plan.json\n"
    "  plots-run --plugin ./libtea.so --env tea --agent sketch\n"
    "  plots-run --check --env tea --plugin ./libtea.so\n"
    "  plots-run --env arm --agent cobyla-sketch --tolerance 0.03 --plot arm.png\n"
    "  plots-run --list\n\n"
    "An environment or agent is NAME or NAME(key=value,...); --list shows every parameter.\n"
    "On a terminal, progress is shown on stderr; Ctrl-C (or SIGTERM, SIGHUP) stops learning and reports what\n"
    "was learned; a second one ends at once.\n"
    "--check of a plugin's environment runs in a child process (--isolate auto; 'on' for every environment,\n"
    "'off' for none): a crash, abort or hang (one call longer than --step-timeout, 10 s) of the environment\n"
    "is the failure of the check that was running, naming the signal, episode, step and actions.\n\n"
    "Exit codes: 0 learned (--check: conforms; --replay: reproduces the demonstration);\n"
    "            1 not learned within budget, no plan exists, stopped, or out of memory (--max-memory)\n"
    "              (--replay: diverges);\n"
    "            2 usage or input error, an option the mode does not read, a parameter without effect or\n"
    "              beyond the memory, an empty value, an output naming another output or an input, an input\n"
    "              that is not a regular file, a write that fails (standard output included) (--replay: a plan\n"
    "              file field that disagrees with its environment, a changed environment or demo);\n"
    "            3 environment contract violation (--check: a check failed), plot script failure or internal error.";

// One entry of --list: its name and description, then a line per parameter.
// A plugin's or data file's text is shown with its control characters
// escaped: a description cannot drive the terminal.
void print_entry(const std::string& name, const std::string& description, const ParameterSpecs& parameters) {
  std::printf("  %-16s %s\n", printable(name).c_str(), printable(description).c_str());
  for (const ParameterSpec& parameter : parameters) {
    std::printf("  %-16s   %s\n", "", printable(describe_parameters({parameter})).c_str());
  }
}

void print_list(const Registry& registry) {
  // Each kind's entries under its own headings, the registry's own (discrete)
  // ones first: "environments:", then "continuous environments:" and so on.
  for (const EnvironmentKind* kind : learning_kinds(registry)) {
    const std::string heading = kind->name() == Registry::kDiscrete ? "" : kind->name() + " ";
    std::printf("%senvironments:\n", heading.c_str());
    for (const ListedEntry& entry : kind->environments(registry)) print_entry(entry.name, entry.description, entry.parameters);
    std::printf("%sagents:\n", heading.c_str());
    for (const ListedEntry& entry : kind->agents(registry)) {
      print_entry(entry.name, entry.description, entry.parameters);
      if (!entry.reads) continue;
      std::printf("  %-16s   reads: %s%s\n", "", demonstration_use_label(*entry.reads).c_str(),
                  entry.reads_depends_on_parameters ? " (with its default parameters; they can lower it)" : "");
    }
  }
}

// The demo a discrete run uses, and where it came from.
struct ChosenDemo {
  Demonstration demo;
  DemoOrigin origin = DemoOrigin::committed;
};

ChosenDemo choose_demo(const EnvironmentChoice& environment, const std::string& demo_file) {
  ChosenDemo chosen;
  if (!demo_file.empty()) {
    chosen.demo = load_demonstration(demo_file);
    chosen.origin = DemoOrigin::file;
  } else {
    chosen.demo = environment.demo();
    chosen.origin = environment.demo_origin;
  }
  if (chosen.demo.environment != environment.name) {
    throw InputError(chosen.demo.source + ": field 'environment' is " + quote_input(chosen.demo.environment) +
                     " but --env is " + quote_input(environment.name));
  }
  return chosen;
}

// --save-plan: checked before the run, written after it.
RunOutputs discrete_outputs(const RunOptions& options) {
  check_writable(options.save_plan, "--save-plan");
  return [&options](const LearnedRun& run) {
    if (options.save_plan.empty()) return;
    const auto& discrete = dynamic_cast<const DiscreteRun&>(run);
    save_learned_plan(options, discrete.result, plan_file_of(discrete.result, discrete.demo_origin));
  };
}

// Learns --env's demo through plots::learn, whatever its kind; `outputs`
// writes what the kind's own flags ask for.
int learn_environment(const RunOptions& options, const Registry& registry, const RunOutputs& outputs) {
  LearnRequest request;
  request.environment = options.environment;
  if (options.agent_given) request.agent = options.agent;
  request.agent_arguments = options.agent_arguments;
  request.demo_file = options.demo_file;
  if (options.tolerance_given) {
    check_tolerance(options.tolerance, "--tolerance");
    request.tolerance = options.tolerance;
  }
  TerminalProgress progress;
  StopToken stop;
  StopOnSignal signals(stop, "plots-run");
  request.runner = runner_options(options, progress, stop);
  const std::unique_ptr<LearnedRun> run = learn(registry, request);
  progress.clear();
  if (!options.quiet) {
    if (options.json || options.json_line) {
      std::cout << run->to_json(json_options(options)) << "\n";
    } else {
      std::cout << run->summary();
    }
    if (options.render) std::cout << run->render();
  }
  outputs(*run);
  return run->report().learned() ? kLearned : kNotLearned;
}

int check_environment_of(const RunOptions& options, const Registry& registry, const EnvironmentKind& kind) {
  const std::unique_ptr<PreparedEnvironment> environment =
      kind.prepare(registry, options.environment, options.demo_file, std::nullopt);
  std::optional<IsolationOptions> isolation;
  if (options.isolation.isolates(registry, environment->name)) isolation = options.isolation.options();
  return print_conformance(options, environment->spec(), environment->demo_source, environment->check(isolation));
}

int replay(const std::string& path, const RunOptions& options, const Registry& registry) {
  const PlanFile plan = load_plan_file(path);
  // The file's kind is the environment's: a plan of one kind cannot run on
  // an environment of the other.
  if (auto kind = registry.environment_kind(parse_spec(plan.environment_spec, path + ": environment").name);
      kind && *kind != plan.kind) {
    throw InputError(path + ": field 'kind' is " + quote_input(plan.kind) + " but environment " +
                     quote_input(plan.environment_spec) + " is " + *kind);
  }
  if (plan.continuous()) return replay_continuous(path, plan, options, registry);
  const EnvironmentChoice environment = registry.choose_environment(plan.environment_spec);
  auto fresh = environment.make();
  // Every field is checked against what it names before anything is
  // replayed: the environment's parameters and actions, the agent's
  // parameters (when the agent is registered), then the demonstration.
  check_plan_environment(plan, environment.parameters, *fresh, path);
  const std::string agent_name = parse_spec(plan.agent_spec, path + ": field 'agent'").name;
  if (registry.agent_kind(agent_name) == std::optional<std::string>(Registry::kDiscrete)) {
    check_plan_agent(plan, registry.choose_agent(plan.agent_spec).parameters, path);
  }
  std::string demo_file = options.demo_file;
  if (demo_file.empty() && plan.demo_origin == DemoOrigin::file) demo_file = plan.demo_source;
  const ChosenDemo chosen = choose_demo(environment, demo_file);
  const Demonstration& demo = chosen.demo;
  check_plan_demo(plan, chosen.origin, demo.source, demo.horizon(), demonstration_sha256(demo), environment.spec(), path);
  const ReplayReport report = replay_plan(plan, *fresh, demo);
  if (!options.quiet) {
    std::printf("plan         %s (%zu actions, agent %s, seed %llu)\n", path.c_str(), plan.plan.size(),
                plan.agent_spec.c_str(), static_cast<unsigned long long>(plan.seed));
    std::printf("environment  %s (H = %zu, demo %s)\n", environment.spec().c_str(), demo.horizon(), demo.source.c_str());
    std::printf("replay       %s\n", report.text(plan.plan_names()).c_str());
  }
  return report.reproduced ? kLearned : kNotLearned;
}

// The modes of plots-run. Each option declares, where it is added, the
// modes that read it; an option given to a mode that does not read it is a
// usage error (it would be ignored), so a new flag is one declaration.
enum Mode : unsigned {
  kListing = 1u << 0,             // --list
  kReplaying = 1u << 1,           // --replay
  kCheckingDiscrete = 1u << 2,    // --check of a discrete environment
  kCheckingContinuous = 1u << 3,  // --check of a continuous environment
  kLearningDiscrete = 1u << 4,
  kLearningContinuous = 1u << 5,
};
constexpr unsigned kChecking = kCheckingDiscrete | kCheckingContinuous;
constexpr unsigned kLearning = kLearningDiscrete | kLearningContinuous;
constexpr unsigned kEveryMode = kListing | kReplaying | kChecking | kLearning;
constexpr unsigned kDiscreteModes = kCheckingDiscrete | kLearningDiscrete;
constexpr unsigned kContinuousModes = kCheckingContinuous | kLearningContinuous;

class OptionModes {
 public:
  // Declares that `option` is read in `modes`; returns it.
  CLI::Option* operator()(CLI::Option* option, unsigned modes) {
    declared_.push_back({option, modes});
    return option;
  }

  // Throws InputError for the first option given on the command line that
  // `mode` does not read, naming the mode as `label` and the options it
  // reads (`leading`, the mode's own flag, first; then in declaration order).
  void refuse_inapplicable(const CLI::App& app, Mode mode, const std::string& label,
                           const std::string& leading = "") const {
    for (const CLI::Option* option : app.get_options()) {
      if (option->count() == 0 || option->get_lnames().empty()) continue;
      const std::string flag = "--" + option->get_lnames().front();
      if (flag == "--help") continue;
      if (modes_of(option, flag) & mode) continue;
      std::string accepted = leading;
      for (const auto& [declared, modes] : declared_) {
        const std::string name = "--" + declared->get_lnames().front();
        if ((modes & mode) && name != leading) accepted += (accepted.empty() ? "" : ", ") + name;
      }
      throw InputError(flag + " does not apply to " + label + " (it reads " + accepted + ")");
    }
  }

  // The options given that only the continuous modes read ("--tolerance and
  // --plot"), or "" when none was given.
  std::string given_continuous_only() const {
    std::vector<std::string> continuous_only;
    bool given = false;
    for (const auto& [option, modes] : declared_) {
      if ((modes & kContinuousModes) == 0 || (modes & ~kContinuousModes) != 0) continue;
      continuous_only.push_back("--" + option->get_lnames().front());
      given = given || option->count() > 0;
    }
    if (!given) return "";
    std::string text;
    for (std::size_t i = 0; i < continuous_only.size(); ++i) {
      text += (i == 0 ? "" : i + 1 == continuous_only.size() ? " and " : ", ") + continuous_only[i];
    }
    return text;
  }

 private:
  unsigned modes_of(const CLI::Option* option, const std::string& flag) const {
    for (const auto& [declared, modes] : declared_) {
      if (declared == option) return modes;
    }
    throw std::logic_error("plots-run: option " + flag + " declares no modes (OptionModes)");
  }

  std::vector<std::pair<const CLI::Option*, unsigned>> declared_;
};

int run(int argc, char** argv) {
  CLI::App app{kDescription, "plots-run"};
  RunOptions options;
  bool list = false;
  bool check = false;
  std::string replay_file;
  std::uint64_t hypotheses = 0;
  std::vector<std::string> plugins;
  OptionModes reads;
  reads(app.add_option("--env", options.environment, "environment spec NAME or NAME(key=value,...) (see --list)")
            ->capture_default_str(),
        kChecking | kLearning);
  reads(app.add_option("--agent", options.agent,
                       "agent spec NAME or NAME(key=value,...) (see --list); default: sketch when the demo has a "
                       "sketch, nosketch otherwise (cobyla-sketch for a continuous environment)"),
        kLearning);
  reads(app.add_option("--seed", options.seed, "seed of the agent's random choices")
            ->capture_default_str()
            ->check(whole_number(false)),
        kLearning);
  reads(app.add_option("--max-episodes", options.max_episodes, "episode budget")
            ->capture_default_str()
            ->check(whole_number(true)),
        kLearning);
  reads(app.add_option("--demo", options.demo_file, "demonstration JSON file (default: the environment's committed demo)")
            ->type_name("FILE"),
        kReplaying | kChecking | kLearning);
  reads(app.add_option("--hypotheses", hypotheses,
                       "the agent's parameter 'hypotheses' (active hypotheses N1 of sketch), as in --agent 'sketch(hypotheses=N)'")
            ->check(whole_number(true)),
        kLearning);
  reads(app.add_flag("--json", options.json, "print the result as JSON"), kLearning);
  reads(app.add_flag("--jsonl", options.json_line, "print the result as JSON on one line (JSON Lines)"), kLearning);
  reads(app.add_flag("--render", options.render, "draw the initial state and the state the plan reaches"), kLearning);
  reads(app.add_flag("--quiet", options.quiet, "print nothing; the exit code tells the outcome"),
        kReplaying | kChecking | kLearning);
  reads(app.add_flag("--list", list, "list registered environments and agents with their parameters, then exit"), kListing);
  reads(app.add_flag("--check", check, "check that --env keeps the environment contract (and fits its demo), then exit"),
        kChecking);
  reads(app.add_option("--replay", replay_file, "replay a plan file on a fresh environment against its demo, then exit")
            ->type_name("FILE"),
        kReplaying);
  add_plugin_option(app, plugins);
  reads(app.get_option("--plugin"), kEveryMode);
  add_memory_option(app, options.max_memory_mebibytes);
  reads(app.get_option("--max-memory"), kEveryMode);
  reads(app.add_option("--save-plan", options.save_plan, "write the learned plan to this plan file (JSON)")->type_name("FILE"),
        kLearning);
  add_isolation_options(app, options.isolation, "--check");
  reads(app.get_option("--isolate"), kCheckingDiscrete);
  reads(app.get_option("--step-timeout"), kCheckingDiscrete);
  reads(app.add_option("--tolerance", options.tolerance,
                       "continuous environments: l2 distance within which a step matches (default: the demo's)"),
        kLearningContinuous);
  reads(app.add_option("--plot", options.plot_file,
                       "continuous environments: draw the demonstrated and learned paths into this PNG file")
            ->type_name("FILE"),
        kLearningContinuous);

  if (auto stop = parse_command_line(app, argc, argv)) return *stop;
  apply_memory_limit(options.max_memory_mebibytes);
  options.agent_given = app.count("--agent") > 0;
  options.tolerance_given = app.count("--tolerance") > 0;
  if (app.count("--hypotheses")) options.agent_arguments.emplace_back("hypotheses", std::to_string(hypotheses));
  refuse_colliding_paths({{"--save-plan", options.save_plan}, {"--plot", options.plot_file}},
                         {{"--demo", options.demo_file}, {"--replay", replay_file}});
  if (options.json && options.json_line) throw InputError("--json and --jsonl: choose one");

  if (list) reads.refuse_inapplicable(app, kListing, "--list", "--list");
  if (!replay_file.empty()) reads.refuse_inapplicable(app, kReplaying, "--replay", "--replay");
  const Registry registry = tool_registry(plugins);
  if (list) {
    print_list(registry);
    return kLearned;
  }
  if (!replay_file.empty()) return replay(replay_file, options, registry);

  const std::string name = parse_spec(options.environment, "--env").name;
  const std::optional<std::string> kind = registry.environment_kind(name);
  if (!kind) throw InputError("unknown environment '" + name + "'; " + registry.list_environments());
  const bool continuous = *kind == ContinuousSection::kKind;
  if (!continuous && *kind != Registry::kDiscrete) {
    throw InputError("environment '" + name + "' is of kind '" + *kind + "', which plots-run cannot run");
  }
  if (const std::string given = reads.given_continuous_only(); !continuous && !given.empty()) {
    throw InputError(given + " apply to continuous environments (" +
                     join(registry.environment_names_of_kind(ContinuousSection::kKind)) + "); '" + name + "' is discrete");
  }
  const std::string which = std::string(continuous ? "continuous" : "discrete") + " environment '" + name + "'";
  if (check) {
    if (continuous) {
      reads.refuse_inapplicable(app, kCheckingContinuous, "--check of " + which, "--check");
    } else {
      reads.refuse_inapplicable(app, kCheckingDiscrete, "--check", "--check");
    }
  } else {
    reads.refuse_inapplicable(app, continuous ? kLearningContinuous : kLearningDiscrete, "learning " + which);
  }
  if (check) return check_environment_of(options, registry, kind_of_environment(registry, options.environment));
  return learn_environment(options, registry, continuous ? continuous_outputs(options) : discrete_outputs(options));
}

}  // namespace

RunnerOptions runner_options(const RunOptions& options, TerminalProgress& progress, const StopToken& stop) {
  RunnerOptions runner;
  runner.seed = options.seed;
  runner.max_episodes = options.max_episodes;
  runner.max_memory_bytes = options.max_memory_mebibytes << 20;
  runner.record_curve = false;
  runner.stop = &stop;
  if (progress.enabled() && !options.quiet) {
    runner.on_progress = [&progress](const LearnProgress& at) {
      char line[160];
      std::snprintf(line, sizeof line, "%llu episodes, %llu steps, longest match %zu of %zu steps, %.1f s",
                    static_cast<unsigned long long>(at.episodes), static_cast<unsigned long long>(at.steps),
                    at.longest_matched, at.horizon, at.wall_seconds);
      progress.show(line);
    };
  }
  return runner;
}

int print_conformance(const RunOptions& options, const std::string& environment, const std::string& demo_source,
                      const ConformanceReport& report) {
  if (!options.quiet) std::cout << "conformance of " << environment << " (demo " << demo_source << "):\n" << report.text();
  if (const ConformanceCheck* failure = report.first_failure()) {
    std::cerr << "plots-run: environment error: check '" << failure->name << "' failed: " << failure->problem << "\n";
    return kInternalError;
  }
  if (!options.quiet) std::cout << "conforms: all " << report.checks.size() << " checks passed\n";
  return kLearned;
}

void save_learned_plan(const RunOptions& options, const RunReport& result, const PlanFile& plan) {
  if (!result.learned()) {
    std::cerr << "plots-run: note: --save-plan: nothing saved, the procedure was not learned\n";
    return;
  }
  save_plan_file(plan, options.save_plan);
  if (!options.quiet && !options.json && !options.json_line) std::printf("plan file    %s\n", options.save_plan.c_str());
}

JsonOptions json_options(const RunOptions& options) {
  JsonOptions json;
  json.one_line = options.json_line;
  return json;
}

}  // namespace plots::cli

int main(int argc, char** argv) {
  return plots::cli::run_guarded("plots-run", [&] { return plots::cli::run(argc, argv); });
}
