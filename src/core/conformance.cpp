#include "plots/conformance.h"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "detail/action_text.h"
#include "detail/conformance_checks.h"

namespace plots {

bool ConformanceReport::passed() const { return first_failure() == nullptr; }

const ConformanceCheck* ConformanceReport::first_failure() const {
  for (const ConformanceCheck& check : checks) {
    if (!check.passed) return &check;
  }
  return nullptr;
}

std::string ConformanceReport::text() const {
  std::string text;
  for (const ConformanceCheck& check : checks) {
    text += (check.passed ? "ok    " : "FAIL  ") + check.name + (check.passed ? "" : ": " + check.problem) +
            (check.note.empty() ? "" : " (" + check.note + ")") + "\n";
  }
  return text;
}

std::vector<std::string> conformance_check_names(bool with_demo, bool offers_snapshots) {
  std::vector<std::string> names = {"builds", "actions have names", "observation length", "reset is repeatable"};
  if (with_demo) names.push_back("steps along the demonstration");
  for (const char* name : {"reset restores the initial state", "deterministic", "instances agree",
                           "out-of-range actions refused", "renders", "demonstration fits"}) {
    names.push_back(name);
  }
  if (offers_snapshots) names.push_back("snapshots restore");
  return names;
}

namespace {

// The discrete kind for the shared checks.
struct DiscreteKind {
  using EnvironmentPtr = std::unique_ptr<Environment>;
  using Observation = plots::Observation;
  using Action = plots::Action;

  const EnvironmentFactory& factory;
  const Demonstration* demo;

  EnvironmentPtr make() const { return factory(); }
  std::size_t default_plan_length() const { return demo ? demo->horizon() : 50; }
  std::vector<Action> random_plan(Environment& environment, Rng& rng, std::size_t length) const {
    std::vector<Action> plan;
    const auto actions = static_cast<std::size_t>(std::max(1, environment.num_actions()));
    for (std::size_t t = 0; t < length; ++t) plan.push_back(static_cast<Action>(uniform_index(rng, actions)));
    return plan;
  }
  Observation reset(Environment& environment) const { return environment.reset(); }
  Observation step(Environment& environment, const Action& action) const { return environment.step(action); }
  bool same(const Observation& a, const Observation& b) const { return a == b; }
  std::size_t declared_size(Environment& environment) const { return environment.observation_size(); }
  std::size_t size(const Observation& observation) const { return observation.size(); }
  std::vector<std::pair<std::string, Action>> out_of_range(Environment& environment) const {
    return {{"-1", -1}, {std::to_string(environment.num_actions()), environment.num_actions()}};
  }
  std::string action_problem(Environment& environment) const {
    if (environment.num_actions() <= 0) return "num_actions() is " + std::to_string(environment.num_actions());
    for (Action a = 0; a < environment.num_actions(); ++a) {
      if (environment.action_name(a).empty()) return "action " + std::to_string(a) + " has an empty name";
    }
    auto other = make();
    for (Action a = 0; a < environment.num_actions(); ++a) {
      if (other->action_name(a) != environment.action_name(a)) {
        return "action " + std::to_string(a) + " is named differently by two instances";
      }
    }
    return "";
  }
  std::string render(Environment& environment) const { return environment.render(); }
  const char* no_rendering() const { return Environment::kNoRendering; }
  std::string demo_problem(Environment& environment) const { return detail::demo_fit_problem(demo, environment); }

  // Follows the demonstration from reset: at each step every action is
  // tried from the matched prefix (restoring a snapshot when the
  // environment offers them, else by reset() and a replay), and the first
  // whose observation is the demonstrated one extends the path. When none
  // does, each is tried twice more, each time on a fresh instance (a flaky
  // step may have failed once; a reset leak may have built up), and then
  // the search goes back to the last step where another action matched too.
  // Returns a problem when a try throws or returns an observation of the
  // wrong length; the path is what was followed.
  std::string follow_demo(const ConformanceOptions& options, detail::DemoPath<Action>& path) const {
    auto environment = make();
    const std::size_t horizon = demo->horizon();
    const std::size_t declared = environment->observation_size();
    const bool snapshots = environment->supports_snapshots();
    std::vector<std::int64_t> words;
    std::vector<std::size_t> begin;  // snapshot t is words[begin[t] .. begin[t + 1])
    std::uint64_t spent = 0;
    auto at_prefix = [&](bool fresh) {
      if (fresh) environment = make();
      if (snapshots) {
        const std::size_t t = path.actions.size();
        environment->restore_state(words.data() + begin[t], begin[t + 1] - begin[t]);
        return;
      }
      environment->reset();
      for (Action action : path.actions) environment->step(action);
      spent += path.actions.size();
    };
    auto where = [&](Action action) {
      return "step " + std::to_string(path.actions.size()) + " of the demonstration's path, after the actions " +
             detail::describe_actions(path.actions) + ", taking action " + std::to_string(action) +
             " (the demonstration's or a one-action neighbour)";
    };
    if (environment->reset() != demo->observations[0]) {
      path.note = "not followed: reset() is not the demonstration's first observation";
      return "";
    }
    if (snapshots) {
      begin = {0};
      environment->save_state(words);
      begin.push_back(words.size());
    }
    const int actions = environment->num_actions();
    std::size_t neighbours = 0;
    // For each step of the path, the other actions that also reproduced its
    // observation: where to go back to when the path comes to a dead end
    // (an aliased step, where two actions look the same but lead apart).
    std::vector<std::vector<Action>> alternatives;
    std::vector<Action> longest;
    auto extend = [&](Action action) {  // the snapshot after the prefix and `action`
      if (snapshots) {
        at_prefix(false);
        environment->step(action);
        environment->save_state(words);
        begin.push_back(words.size());
      }
      path.actions.push_back(action);
    };
    auto retract = [&] {
      path.actions.pop_back();
      if (snapshots) {
        begin.pop_back();
        words.resize(begin.back());
      }
    };
    bool exhausted = false;
    while (path.actions.size() < horizon && spent <= options.demo_search_steps) {
      const std::size_t t = path.actions.size();
      std::vector<Action> matches;
      for (int round = 0; round < 3 && matches.empty(); ++round) {
        for (Action action = 0; action < actions; ++action) {
          at_prefix(round > 0);
          Observation next;
          try {
            next = environment->step(action);
          } catch (const std::exception& e) {
            return where(action) + ": step() threw: " + e.what();
          } catch (...) {
            return where(action) + ": step() threw an exception that is not a std::exception";
          }
          ++spent;
          if (round == 0) ++neighbours;
          if (next.size() != declared) {
            return where(action) + ": the observation has " + std::to_string(next.size()) +
                   " values but observation_size() is " + std::to_string(declared);
          }
          if (next == demo->observations[t + 1]) matches.push_back(action);
        }
      }
      if (!matches.empty()) {
        alternatives.emplace_back(matches.begin() + 1, matches.end());
        extend(matches.front());
        if (path.actions.size() > longest.size()) longest = path.actions;
        continue;
      }
      // A dead end: back to the last step with an alternative left.
      while (!alternatives.empty() && alternatives.back().empty()) {
        alternatives.pop_back();
        retract();
      }
      if (alternatives.empty()) {
        exhausted = true;
        break;
      }
      const Action next = alternatives.back().front();
      alternatives.back().erase(alternatives.back().begin());
      retract();
      extend(next);
    }
    const bool whole = longest.size() == horizon;
    path.actions = longest;
    path.note = "followed " + std::to_string(longest.size()) + " of " + std::to_string(horizon) + " steps, " +
                std::to_string(neighbours) + " one-action tries" +
                (whole ? ""
                 : exhausted
                     ? "; no sequence of actions reproduces the rest (or the demo does not fit)"
                     : "; then the search budget ran out");
    return "";
  }
};

// Why restoring snapshots does not continue exactly as the environment did
// after saving them, or "". For each plan, the state after its first half
// is saved, the plan goes on, and the snapshot is restored on the same
// instance and on a fresh one moved elsewhere first: the second half must
// give the same observations and the same picture every time.
std::string snapshot_problem(const EnvironmentFactory& make, const std::vector<std::vector<Action>>& plans) {
  auto environment = make();
  auto fresh = make();
  for (const std::vector<Action>& plan : plans) {
    const std::size_t cut = plan.size() / 2;
    environment->reset();
    for (std::size_t t = 0; t < cut; ++t) environment->step(plan[t]);
    std::vector<std::int64_t> words;
    environment->save_state(words);
    std::vector<Observation> after;
    for (std::size_t t = cut; t < plan.size(); ++t) after.push_back(environment->step(plan[t]));
    const std::string picture = environment->render();

    for (Environment* target : {environment.get(), fresh.get()}) {
      const std::string where = target == fresh.get() ? "on a fresh instance" : "on the same instance";
      target->reset();
      if (!plan.empty()) target->step(plan.back());  // stand somewhere else first
      target->restore_state(words.data(), words.size());
      for (std::size_t t = cut; t < plan.size(); ++t) {
        if (target->step(plan[t]) != after[t - cut]) {
          return "after restoring the snapshot taken after step " + std::to_string(cut) + " " + where +
                 ", step " + std::to_string(t) + " gives another observation than it did after the save";
        }
      }
      if (target->render() != picture) {
        return "after restoring a snapshot " + where + ", render() draws another picture than after the save";
      }
    }
  }
  return "";
}

}  // namespace

ConformanceReport check_environment(const EnvironmentFactory& given, const Demonstration* demo,
                                    const ConformanceOptions& options) {
  const EnvironmentFactory make = options.watch && given ? watch_environment(given, *options.watch) : given;
  const DiscreteKind kind{make, demo};
  ConformanceReport report = detail::run_conformance_checks(kind, options);
  const bool built = !report.checks.empty() && report.checks.front().passed;
  // Snapshots are optional: only an environment that offers them is held to them.
  bool offers_snapshots = false;
  if (built) {
    try {
      offers_snapshots = make()->supports_snapshots();
    } catch (...) {
      // it built once; a factory that then throws failed the checks above
    }
  }
  if (offers_snapshots) {
    detail::run_check(report, options, "snapshots restore", [&] {
      const std::size_t length = options.plan_length > 0 ? options.plan_length : kind.default_plan_length();
      Rng rng = make_rng(options.seed, 0x736e6170ull);  // "snap"
      auto probe = make();
      std::vector<std::vector<Action>> plans;
      for (std::size_t p = 0; p < options.random_plans; ++p) plans.push_back(kind.random_plan(*probe, rng, length));
      return snapshot_problem(make, plans);
    });
  }
  return report;
}

namespace {

std::string report_json(const ConformanceReport& report) {
  nlohmann::json checks = nlohmann::json::array();
  for (const ConformanceCheck& check : report.checks) {
    checks.push_back({{"name", check.name}, {"passed", check.passed}, {"problem", check.problem}, {"note", check.note}});
  }
  return checks.dump();
}

ConformanceReport read_report(const std::string& text) {
  ConformanceReport report;
  if (text.empty()) return report;
  for (const nlohmann::json& check : nlohmann::json::parse(text)) {
    report.checks.push_back({check.at("name").get<std::string>(), check.at("passed").get<bool>(),
                             check.at("problem").get<std::string>(), check.at("note").get<std::string>()});
  }
  return report;
}

}  // namespace

ConformanceReport check_environment_isolated(const EnvironmentFactory& make, const Demonstration* demo,
                                             const ConformanceOptions& options, const IsolationOptions& isolation) {
  if (!isolation_supported()) return check_environment(make, demo, options);
  const IsolatedResult result = run_isolated(
      [&](IsolationContext& context) {
        ConformanceOptions watched = options;
        watched.watch = &context.watch();
        watched.on_check = [&](const ConformanceReport& so_far) {
          if (options.on_check) options.on_check(so_far);
          context.send_progress(report_json(so_far));
        };
        return report_json(check_environment(make, demo, watched));
      },
      isolation);
  if (result.completed) return read_report(result.answer);
  // The checks finished before the child died, and the one it died in.
  ConformanceReport report = read_report(result.progress);
  std::string running = result.position ? result.position->stage : "";
  if (running.empty()) running = "builds";
  if (!report.checks.empty() && report.checks.back().name == running) running += " (continued)";
  report.checks.push_back({running, false, "the check's process " + result.failure});
  return report;
}

}  // namespace plots
