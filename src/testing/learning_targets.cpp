// Learning targets (plots/testing.h): a domain states its budgets once and
// every registered agent of the named families is held to them.
#include <algorithm>
#include <exception>
#include <sstream>

#include "plots/errors.h"
#include "plots/testing.h"

namespace plots::testing {

std::string LearningVerdict::describe() const {
  std::ostringstream out;
  out << environment << " x " << agent << ", seed " << seed << ": ";
  if (passed) {
    out << "learned in " << result.episodes << " episodes";
  } else {
    out << problem;
  }
  return out.str();
}

std::vector<LearningVerdict> learns_within(const LearningTarget& target, const Registry& registry) {
  const EnvironmentChoice environment = registry.choose_environment(target.environment);
  const Demonstration demo = environment.demo();
  for (const std::string& excepted : target.except) registry.agent(excepted);  // an unknown name is an error

  std::vector<std::string> agents;
  for (const std::string& name : registry.agent_names_of_kind(Registry::kDiscrete)) {
    const AgentEntry& entry = registry.agent(name);
    const bool in_family =
        std::find(target.families.begin(), target.families.end(), entry.family) != target.families.end();
    const bool excepted = std::find(target.except.begin(), target.except.end(), name) != target.except.end();
    if (in_family && !excepted && !entry.needs.unmet(demo.structure, demo.source)) agents.push_back(name);
  }
  if (agents.empty()) {
    throw InputError("learning target for '" + target.environment + "' matches no registered agent");
  }

  std::vector<LearningVerdict> verdicts;
  for (const std::string& name : agents) {
    for (const std::uint64_t seed : target.seeds) {
      LearningVerdict verdict;
      verdict.environment = environment.spec();
      verdict.agent = name;
      verdict.seed = seed;
      try {
        RunnerOptions options;
        options.seed = seed;
        options.max_episodes = target.budget;
        EpisodeRunner runner(environment.make, demo, options);
        auto agent = registry.agent(name).make_default();
        verdict.result = runner.learn(*agent, name);
        // A learned plan has been replayed on fresh instances by the runner
        // (EpisodeRunner::learn), which throws if it diverges.
        if (!verdict.result.learned()) {
          verdict.problem = "not learned within " + std::to_string(target.budget) + " episodes (" +
                            outcome_id(verdict.result.outcome) + ")";
        }
      } catch (const std::exception& error) {
        verdict.problem = std::string("threw: ") + error.what();
      }
      verdict.passed = verdict.problem.empty();
      verdicts.push_back(std::move(verdict));
    }
  }
  return verdicts;
}

}  // namespace plots::testing
