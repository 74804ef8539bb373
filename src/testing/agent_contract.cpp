// The agent contract checks of plots/testing.h. Each check compares runs of
// fresh agents from the same maker under the same runner options, so what it
// finds is the agent's doing: the environment is held to its own contract by
// the runner (and by plots/conformance.h), and an EnvironmentContractError
// here fails the check that met it, naming it.
#include <exception>
#include <sstream>

#include "plots/errors.h"
#include "plots/testing.h"

namespace plots::testing {
namespace {

const char* const kDeterministic = "same seed, same run";
const char* const kRepeatedSteps = "repeated steps change no count";
const char* const kDemonstrationUse = "reads the demonstrated observations only if it needs them";
const char* const kRefusesUnmetNeeds = "refuses a demonstration without what it needs";
const char* const kNoFalseVerdict = "claims no plan only where none exists";

// Forwards everything, repeated steps included (so that this check tests
// one thing), but starts the agent without the demonstrated observations
// (Task::demonstration), which only an imitation learner may read.
class WithoutDemonstration final : public ForwardingAgent {
 public:
  using ForwardingAgent::ForwardingAgent;
  void start(const Task& task) override {
    Task stripped = task;
    stripped.demonstration.clear();
    inner().start(stripped);
  }
  std::size_t repeated_steps() override { return inner().repeated_steps(); }
};

LearnResult run(Agent& agent, const EnvironmentFactory& make_environment, const Demonstration& demo,
                const AgentContractOptions& options, bool snapshots) {
  RunnerOptions runner_options;
  runner_options.seed = options.seed;
  runner_options.max_episodes = options.max_episodes;
  runner_options.use_snapshots = snapshots;
  EpisodeRunner runner(make_environment, demo, runner_options);
  return runner.learn(agent, "agent");
}

// What two runs of one agent differ in, the first field that does; empty
// when they are the same run.
std::string difference(const LearnResult& a, const LearnResult& b) {
  std::ostringstream out;
  if (a.outcome != b.outcome) {
    out << "outcome " << outcome_id(a.outcome) << " against " << outcome_id(b.outcome);
  } else if (a.episodes != b.episodes) {
    out << a.episodes << " episodes against " << b.episodes;
  } else if (a.steps != b.steps) {
    out << a.steps << " steps against " << b.steps;
  } else if (a.plan != b.plan) {
    out << "different plans";
  } else if (a.matched_per_episode != b.matched_per_episode) {
    out << "different matched prefixes per episode";
  } else if (a.backtracks != b.backtracks) {
    out << a.backtracks << " backtracks against " << b.backtracks;
  } else if (a.agent_stats != b.agent_stats) {
    out << "different agent statistics";
  }
  return out.str();
}

ConformanceCheck check(const std::string& name, const std::function<std::string()>& body) {
  ConformanceCheck result;
  result.name = name;
  try {
    result.problem = body();
  } catch (const std::exception& error) {
    result.problem = std::string("threw: ") + error.what();
  } catch (...) {
    result.problem = "threw something that is not a std::exception";
  }
  result.passed = result.problem.empty();
  return result;
}

Demonstration without_sketch(Demonstration demo) {
  demo.structure = SketchAnnotation{};
  return demo;
}

Demonstration without_alignment(Demonstration demo) {
  demo.structure.alignment.reset();
  return demo;
}

}  // namespace

const std::vector<std::string>& agent_contract_check_names() {
  static const std::vector<std::string> names = {kDeterministic, kRepeatedSteps, kDemonstrationUse,
                                                 kRefusesUnmetNeeds, kNoFalseVerdict};
  return names;
}

ConformanceReport check_agent(const AgentMaker& make_agent, const EnvironmentFactory& make_environment,
                              const Demonstration& demo, const AgentNeeds& needs,
                              const AgentContractOptions& options) {
  ConformanceReport report;
  // The run every other is compared with: as the tools run it, snapshots on.
  LearnResult reference;
  std::string reference_problem;
  try {
    auto agent = make_agent();
    reference = run(*agent, make_environment, demo, options, true);
  } catch (const std::exception& error) {
    reference_problem = std::string("the agent's run threw: ") + error.what();
  } catch (...) {
    reference_problem = "the agent's run threw something that is not a std::exception";
  }
  const auto against_reference = [&](const std::string& what, const std::function<LearnResult()>& other) {
    return [&, what, other]() -> std::string {
      if (!reference_problem.empty()) return reference_problem;
      const std::string differs = difference(reference, other());
      return differs.empty() ? std::string() : what + ": " + differs;
    };
  };

  report.checks.push_back(check(kDeterministic, against_reference("a second run with the same seed", [&] {
                                  auto agent = make_agent();
                                  return run(*agent, make_environment, demo, options, true);
                                })));

  report.checks.push_back(check(kRepeatedSteps, [&]() -> std::string {
    const std::string without_snapshots = against_reference("asked at every step, without snapshots", [&] {
      ForwardingAgent every_step(make_agent());
      return run(every_step, make_environment, demo, options, false);
    })();
    if (!without_snapshots.empty()) return without_snapshots;
    return against_reference("asked at every step, with snapshots", [&] {
      ForwardingAgent every_step(make_agent());
      return run(every_step, make_environment, demo, options, true);
    })();
  }));

  report.checks.push_back(check(kDemonstrationUse, [&]() -> std::string {
    if (!reference_problem.empty()) return reference_problem;
    WithoutDemonstration stripped(make_agent());
    LearnResult without;
    try {
      without = run(stripped, make_environment, demo, options, true);
    } catch (const InputError& refused) {
      return std::string();  // it needs them, and says so
    }
    const std::string differs = difference(reference, without);
    return differs.empty() ? std::string()
                           : "started without the demonstrated observations it ran differently (" + differs +
                                 "), so it reads them; an agent that reads them must refuse to run without them";
  }));

  report.checks.push_back(check(kRefusesUnmetNeeds, [&]() -> std::string {
    std::vector<std::pair<std::string, Demonstration>> lacking;
    if (needs.sketch && demo.structure.sketch) lacking.emplace_back("a sketch", without_sketch(demo));
    if (needs.alignment && demo.structure.alignment) lacking.emplace_back("an alignment", without_alignment(demo));
    for (const auto& [what, lacking_demo] : lacking) {
      try {
        auto agent = make_agent();
        run(*agent, make_environment, lacking_demo, options, true);
        return "it declares that it needs " + what + ", but ran on a demonstration without one";
      } catch (const InputError&) {
        // refused, as declared
      }
    }
    return std::string();
  }));

  report.checks.push_back(check(kNoFalseVerdict, [&]() -> std::string {
    // The demonstration is one the environment reproduces (check_agent's
    // precondition), so a plan exists: an agent that reports none has
    // pruned a branch it had not refuted. The runner confirms a verdict's
    // evidence, not that the search behind it was complete.
    if (!reference_problem.empty()) return reference_problem;
    if (reference.outcome != Outcome::no_plan_exists) return std::string();
    return "it reported that no plan reproduces the demonstration after " + std::to_string(reference.episodes) +
           " episodes, but the demonstration was recorded from this environment";
  }));
  return report;
}

ConformanceReport check_agent(const AgentEntry& agent, const EnvironmentFactory& make_environment,
                              const Demonstration& demo, const AgentContractOptions& options) {
  return check_agent([&agent] { return agent.make_default(); }, make_environment, demo, agent.needs, options);
}

}  // namespace plots::testing
