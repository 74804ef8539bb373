#include "plots/episode_runner.h"

#include <algorithm>
#include <exception>
#include <limits>
#include <utility>

#include "detail/action_text.h"
#include "detail/run_bookkeeping.h"
#include "plots/isolation.h"

namespace plots {

EnvironmentFailure::EnvironmentFailure(const std::string& message, LearnResult partial)
    : EnvironmentContractError(message), partial_(std::make_shared<const LearnResult>(std::move(partial))) {}

EpisodeRunner::EpisodeRunner(EnvironmentFactory make_environment, Demonstration demo, RunnerOptions options)
    : make_environment_(std::move(make_environment)), demo_(std::move(demo)), options_(std::move(options)) {
  if (!make_environment_) throw Error("EpisodeRunner: no environment factory given");
  auto probe = make_environment_();
  check_fits(demo_, *probe);
  demo_sha256_ = demonstration_sha256(demo_);
}

namespace {

using detail::describe_actions;
using detail::describe_observation;

// Where the environment stands within an episode, for messages.
struct Position {
  std::uint64_t episode = 0;  // 1-based
  std::size_t step = 0;       // 0-based step being taken
};

// One environment instance driven along a path of matched actions: what
// the learning loop, the verdict's confirmation and nothing else use to
// reset, step, snapshot and restore. It keeps the snapshot after every
// matched step of the current path (when snapshots are in use), so a later
// episode that repeats the first n steps starts from snapshot n. Every call
// into the environment is checked against the contract and the
// demonstration; anything the environment throws comes back as an
// EnvironmentContractError naming the position. A watch, when given, is
// told the position before every call.
class PathDriver {
 public:
  PathDriver(Environment& environment, const Demonstration& demo, bool use_snapshots, std::uint64_t& simulator_steps,
             EnvironmentWatch* watch)
      : environment_(environment),
        demo_(demo),
        observation_size_(environment.observation_size()),
        snapshots_(use_snapshots && environment.supports_snapshots()),
        simulator_steps_(simulator_steps),
        watch_(watch) {
    next_.reserve(observation_size_);
  }

  bool uses_snapshots() const { return snapshots_; }
  const std::vector<Action>& path() const { return path_; }

  // Stands the environment after the first `repeated` actions of the
  // current path (which all matched) and drops the rest of the path.
  // An episode that repeats nothing starts with reset(), never from a
  // snapshot: it is as cheap, every such episode checks that reset()
  // restores the initial state, and so the initial state needs no snapshot.
  void start_episode(std::size_t repeated, std::uint64_t episode) {
    if (snapshots_ && repeated > 0 && snapshot_begin_.size() > repeated) {
      path_.resize(repeated);
      guarded({episode, repeated}, "restore_state()", [&] {
        environment_.restore_state(snapshot_words_.data() + snapshot_begin_[repeated - 1],
                                   snapshot_begin_[repeated] - snapshot_begin_[repeated - 1]);
      });
      snapshot_words_.resize(snapshot_begin_[repeated]);
      snapshot_begin_.resize(repeated + 1);
      return;
    }
    replay_.assign(path_.begin(), path_.begin() + static_cast<std::ptrdiff_t>(repeated));
    path_.clear();
    reset(episode);
    for (Action action : replay_) {
      const std::size_t step = path_.size();
      if (!take(action, episode)) {
        throw EnvironmentContractError("episode " + std::to_string(episode) + ": replaying the matched prefix " +
                                       describe_actions(replay_) + " diverged at step " + std::to_string(step) +
                                       "; the environment is not deterministic");
      }
    }
  }

  // Takes `action` as step path().size() of episode `episode`; returns
  // whether it reproduced the demonstrated observation. A match extends the
  // path. The observation is next_observation() until the next call.
  bool take(Action action, std::uint64_t episode) {
    const Position at{episode, path_.size()};
    step(at, action);
    if (!same_observation(next_, demo_.observations[at.step + 1])) return false;
    path_.push_back(action);
    save_snapshot(at);
    return true;
  }

  const Observation& next_observation() const { return next_; }

 private:
  // Tells the watch that a call begins, and that it ended however it ends.
  struct Watched {
    Watched(EnvironmentWatch* watch, const char* what, const Position& at, const Action* action) : watch_(watch) {
      watch_->entering(what, at.episode, at.step, action ? std::optional<Action>(*action) : std::nullopt);
    }
    ~Watched() { watch_->left(); }
    EnvironmentWatch* watch_;
  };

  // Runs `call` into the environment (taking `*action`, if given), turning
  // whatever it throws into an EnvironmentContractError naming the position.
  // Several calls an episode come through here, so the message is built out
  // of line and only on failure.
  template <class Call>
  void guarded(const Position& at, const char* what, Call call, const Action* action = nullptr) {
    try {
      if (watch_) {
        const Watched watched(watch_, what, at, action);
        call();
      } else {
        call();
      }
    } catch (const ActionOutOfRange&) {
      throw;  // the agent's mistake, not the environment's: step() refused the action before applying it
    } catch (const std::exception& e) {
      throw_failure(at, what, action, std::string("threw: ") + e.what());
    } catch (...) {
      throw_failure(at, what, action, "threw an exception that is not a std::exception");
    }
  }

  [[noreturn]] __attribute__((noinline, cold)) void throw_failure(const Position& at, const char* what,
                                                                  const Action* action,
                                                                  const std::string& thrown) const {
    throw EnvironmentContractError("episode " + std::to_string(at.episode) + ", step " + std::to_string(at.step) +
                                   ", after the actions " + describe_actions(path_) +
                                   (action ? ", taking action " + std::to_string(*action) : std::string()) + ": " +
                                   what + " " + thrown);
  }

  void reset(std::uint64_t episode) {
    // Copied into next_'s storage, not moved: a move (or swap) read the
    // returned vector as one 16-byte load right after reset() had stored
    // it in 8-byte parts, a store the processor cannot forward (half of
    // this function's samples on Piano, an episode of three steps).
    guarded({episode, 0}, "reset()", [&] {
      const Observation initial = environment_.reset();
      next_.assign(initial.begin(), initial.end());
    });
    if (!same_observation(next_, demo_.observations[0])) {
      throw EnvironmentContractError(
          "episode " + std::to_string(episode) + ": reset() did not restore the initial state: it returned " +
          describe_observation(next_) + ", the demonstration starts with " +
          describe_observation(demo_.observations[0]));
    }
    // No snapshot of the initial state: an episode that repeats nothing
    // starts with reset(), so it would never be restored.
    snapshot_words_.clear();
    snapshot_begin_.assign(1, 0);
  }

  void step(const Position& at, Action action) {
    guarded(at, "step()", [&] { environment_.step_into(action, next_); }, &action);
    ++simulator_steps_;
    if (next_.size() != observation_size_) {
      throw EnvironmentContractError("episode " + std::to_string(at.episode) + ", step " + std::to_string(at.step) +
                                     ": the observation has " + std::to_string(next_.size()) +
                                     " values, but the environment's observation_size() is " +
                                     std::to_string(observation_size_));
    }
  }

  // The snapshot of the state after path_ (taken after a match).
  void save_snapshot(const Position& at) {
    if (!snapshots_) return;
    guarded(at, "save_state()", [&] { environment_.save_state(snapshot_words_); });
    snapshot_begin_.push_back(snapshot_words_.size());
  }

  // Observations are a few values in most domains, where a loop beats a
  // call to memcmp (the runner compares one a step).
  static bool same_observation(const Observation& a, const Observation& b) {
    const std::size_t size = a.size();
    if (size != b.size()) return false;
    if (size > 8) return std::equal(a.begin(), a.end(), b.begin());
    for (std::size_t i = 0; i < size; ++i) {
      if (a[i] != b[i]) return false;
    }
    return true;
  }

  Environment& environment_;
  const Demonstration& demo_;
  const std::size_t observation_size_;
  const bool snapshots_;
  std::uint64_t& simulator_steps_;
  EnvironmentWatch* const watch_;
  std::vector<Action> path_;
  std::vector<Action> replay_;  // the prefix being replayed after a reset
  Observation next_;
  // Snapshot d (the state after path_[0..d)) is
  // snapshot_words_[snapshot_begin_[d - 1] .. snapshot_begin_[d]), for every
  // 1 <= d <= path_.size(): memory O(H) times the size of a snapshot.
  std::vector<std::int64_t> snapshot_words_;
  std::vector<std::size_t> snapshot_begin_;
};

// How many fresh instances a verdict is confirmed on: a learned plan is
// replayed on each, and so is the evidence for "no plan exists". With a
// step that fails at random with probability p, one replay lets a flake
// through with probability p; two, p^2.
constexpr int kConfirmingInstances = 2;

// Replays `plan` on brand-new environments and compares every observation
// with the demonstration. A failure means the environment is not
// deterministic (or not freshly constructed the same way), which breaks the
// contract every agent relies on.
void verify_on_fresh_instances(const EnvironmentFactory& make_environment, const Demonstration& demo,
                               const std::vector<Action>& plan, std::uint64_t& simulator_steps,
                               EnvironmentWatch* watch) {
  for (int instance = 1; instance <= kConfirmingInstances; ++instance) {
    const std::string which = instance == 1 ? "a fresh" : "a second fresh";
    if (watch) watch->stage(instance == 1 ? "verifying the learned plan on a fresh instance"
                                          : "verifying the learned plan on a second fresh instance");
    auto fresh = make_environment();
    PathDriver driver(*fresh, demo, /*use_snapshots=*/false, simulator_steps, watch);
    try {
      driver.start_episode(0, 1);
    } catch (const EnvironmentContractError& e) {
      throw EnvironmentContractError("verification on " + which + " '" + demo.environment + "' environment: " +
                                     e.what());
    }
    for (std::size_t t = 0; t < plan.size(); ++t) {
      if (!driver.take(plan[t], 1)) {
        throw EnvironmentContractError("verification: replaying the learned plan on " + which + " '" +
                                       demo.environment + "' environment diverges from the demonstration at step " +
                                       std::to_string(t) + "; the environment is not deterministic");
      }
    }
  }
}

// Every episode of a run, compactly: how many steps it repeated from the
// previous one and the actions it took after them (all matched but the
// last). Enough to replay the whole run, which is how a "no plan" verdict
// is confirmed. With agents that say what they repeat it grows by a few
// words an episode; for one that does not (every step is new) it is capped
// and then dropped, and such an agent's verdict goes unconfirmed.
struct EpisodeLog {
  static constexpr std::size_t kMostActions = std::size_t{1} << 25;  // 128 MB of actions

  // One record an episode, of two 32-bit words (new_begin is below
  // kMostActions), so a run of many short episodes adds 8 bytes and one
  // push an episode.
  struct Episode {
    std::uint32_t repeated;
    std::uint32_t new_begin;  // into new_actions
  };

  bool kept = true;
  std::vector<Episode> episodes;
  std::vector<Action> new_actions;

  void begin_episode(std::size_t repeated_steps) {
    if (!kept) return;
    if (repeated_steps > std::numeric_limits<std::uint32_t>::max()) {
      drop();
      return;
    }
    episodes.push_back(Episode{static_cast<std::uint32_t>(repeated_steps), static_cast<std::uint32_t>(new_actions.size())});
  }
  void add(Action action) {
    if (!kept) return;
    if (new_actions.size() >= kMostActions) {
      drop();
      return;
    }
    new_actions.push_back(action);
  }
  // Where episode e's actions end in new_actions.
  std::size_t new_end(std::size_t e) const {
    return e + 1 < episodes.size() ? episodes[e + 1].new_begin : new_actions.size();
  }
  void drop() {
    kept = false;
    std::vector<Episode>().swap(episodes);
    std::vector<Action>().swap(new_actions);
  }
};

// Replays every logged episode on fresh instances and checks that each
// goes as it went: its matched steps match again and its last step fails
// again. Returns normally if the evidence holds.
void confirm_no_plan(const EnvironmentFactory& make_environment, const Demonstration& demo, const EpisodeLog& log,
                     bool use_snapshots, std::uint64_t& simulator_steps, EnvironmentWatch* watch) {
  for (int instance = 1; instance <= kConfirmingInstances; ++instance) {
    if (watch) watch->stage(instance == 1 ? "confirming the no-plan verdict on a fresh instance"
                                          : "confirming the no-plan verdict on a second fresh instance");
    auto fresh = make_environment();
    PathDriver driver(*fresh, demo, use_snapshots, simulator_steps, watch);
    for (std::size_t e = 0; e < log.episodes.size(); ++e) {
      const std::uint64_t episode = e + 1;
      driver.start_episode(log.episodes[e].repeated, episode);
      const std::size_t begin = log.episodes[e].new_begin;
      const std::size_t end = log.new_end(e);
      auto refuted = [&](std::size_t step, const std::string& how) {
        return EnvironmentContractError(
            "the verdict \"" + describe(Outcome::no_plan_exists) + "\" does not hold up: replayed on " +
            (instance == 1 ? "a fresh '" : "a second fresh '") + demo.environment + "' environment, episode " +
            std::to_string(episode) + " step " + std::to_string(step) + " " + how +
            "; the environment is not deterministic");
      };
      for (std::size_t i = begin; i < end; ++i) {
        const bool should_match = i + 1 < end;
        const std::size_t step = driver.path().size();
        if (driver.take(log.new_actions[i], episode) != should_match) {
          throw refuted(step, should_match ? "no longer matches the demonstration" : "now matches the demonstration");
        }
        if (!should_match) {
          // The mismatch the verdict rests on, tried once more from the
          // same prefix: it must fail again, the same way.
          const Observation failed = driver.next_observation();
          driver.start_episode(step, episode);
          if (driver.take(log.new_actions[i], episode)) throw refuted(step, "matches the demonstration when tried again");
          if (driver.next_observation() != failed) throw refuted(step, "gives another observation when tried again");
        }
      }
    }
  }
}

}  // namespace

LearnResult EpisodeRunner::learn(Agent& agent, const std::string& agent_name) {
  const std::size_t horizon = demo_.horizon();
  LearnResult result;
  detail::RunBookkeeping bookkeeping(result, options_, demo_.environment, agent_name, horizon, demo_.source,
                                     demo_sha256_);
  auto environment = make_environment_();

  Task task;
  task.num_actions = environment->num_actions();
  for (Action a = 0; a < task.num_actions; ++a) task.action_names.push_back(environment->action_name(a));
  task.horizon = horizon;
  task.structure = demo_.structure;
  task.demo_source = demo_.source;
  task.environment = demo_.environment;
  task.demonstration = demo_.observations;
  agent.start(task);

  auto finish = [&] {
    result.action_names = task.action_names;
    result.plan_names.clear();
    for (Action a : result.plan) result.plan_names.push_back(task.action_names[static_cast<std::size_t>(a)]);
    bookkeeping.finish(agent.stats(), result.plan.size());
  };

  Rng rng = make_rng(options_.seed, kAgentStream);
  if (watch_) watch_->stage("learning");
  PathDriver driver(*environment, demo_, options_.use_snapshots, result.simulator_steps, watch_);
  EpisodeLog log;
  // result.plan agrees with the driver's path on its first `plan_agrees`
  // actions, so keeping the longest matched prefix costs only what is new.
  std::size_t plan_agrees = 0;
  bool finished = false;

  try {
    while (!finished && result.episodes < options_.max_episodes) {
      if (bookkeeping.stop_requested()) {
        result.outcome = Outcome::stopped;
        break;
      }
      if (bookkeeping.memory_limit_reached()) {
        result.outcome = Outcome::memory_limit;
        break;
      }
      if (!agent.begin_episode()) {
        if (log.kept) {
          confirm_no_plan(make_environment_, demo_, log, options_.use_snapshots, result.simulator_steps, watch_);
        }
        result.outcome = Outcome::no_plan_exists;
        break;
      }
      const std::size_t repeated = agent.repeated_steps();
      if (repeated > driver.path().size()) {
        throw Error("agent '" + agent_name + "' asked to repeat " + std::to_string(repeated) +
                    " steps of the previous episode, which matched only " + std::to_string(driver.path().size()));
      }
      ++result.episodes;
      driver.start_episode(repeated, result.episodes);
      result.steps += repeated;
      plan_agrees = std::min(plan_agrees, repeated);
      log.begin_episode(repeated);

      for (std::size_t step = repeated; step < horizon; ++step) {
        // After reset() or a match the current observation is the demo's.
        const Action action = agent.propose(step, demo_.observations[step], rng);
        log.add(action);
        const bool matched = driver.take(action, result.episodes);
        ++result.steps;
        // This episode took result.plan's first `step` actions and now its
        // next one: that step matched in an earlier episode after the same
        // actions from reset, so a mismatch now is the environment's.
        const bool matched_before = plan_agrees == step && step < result.plan.size() && result.plan[step] == action;
        if (matched_before && !matched) {
          throw EnvironmentContractError(
              "episode " + std::to_string(result.episodes) + ", step " + std::to_string(step) + ": the actions " +
              describe_actions(std::vector<Action>(result.plan.begin(), result.plan.begin() + static_cast<std::ptrdiff_t>(step) + 1)) +
              " reproduced the demonstration in an earlier episode and now do not; the environment is not deterministic");
        }
        agent.observe(step, action, driver.next_observation(), matched);
        if (!matched) break;
        if (matched_before) ++plan_agrees;
      }
      const std::vector<Action>& path = driver.path();
      if (path.size() > result.plan.size()) {
        result.plan.resize(plan_agrees);
        result.plan.insert(result.plan.end(), path.begin() + static_cast<std::ptrdiff_t>(plan_agrees), path.end());
        plan_agrees = path.size();
      }
      bookkeeping.episode_ended(path.size(), result.plan.size());
      if (path.size() == horizon) {
        verify_on_fresh_instances(make_environment_, demo_, result.plan, result.simulator_steps, watch_);
        result.outcome = Outcome::learned;
        finished = true;
      }
    }
  } catch (const EnvironmentContractError& e) {
    // The episode that failed may have matched further than any before it.
    if (driver.path().size() > result.plan.size()) result.plan = driver.path();
    result.outcome = Outcome::budget_exhausted;
    finish();
    // The message first: the order in which a call's arguments are
    // evaluated is unspecified, and `result` is moved into the other one.
    const std::string message = std::string(e.what()) + " (after " + std::to_string(result.episodes) +
                                " episodes, " + std::to_string(result.steps) + " steps; longest matched prefix " +
                                std::to_string(result.plan.size()) + " of " + std::to_string(horizon) + ")";
    throw EnvironmentFailure(message, std::move(result));
  }

  finish();
  return result;
}

std::string to_json(const LearnResult& result, JsonOptions options) {
  nlohmann::json document = detail::run_report_json(result, options);
  document["action_names"] = result.action_names;
  document["plan"] = result.plan;
  document["plan_names"] = result.plan_names;
  document["plan_length"] = result.plan.size();
  return detail::dump(document, options);
}

}  // namespace plots
