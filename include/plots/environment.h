// The simulator interface. A plots environment is deterministic and
// resettable: the same action sequence from reset() always yields the same
// observations. Observations are flat integer vectors compared by exact
// equality, which is what "the agent reproduced the demonstrated observation"
// means in a discrete domain. Only the EpisodeRunner resets or steps an
// environment; agents never hold one.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <functional>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "plots/errors.h"
#include "plots/export.h"

namespace plots {

using Action = int;

// What a camera (or a microphone) would record at one moment. Its length is
// fixed per environment (Environment::observation_size()).
using Observation = std::vector<std::int32_t>;

struct PLOTS_API ObservationHash {
  std::size_t operator()(const Observation& observation) const noexcept {
    // FNV-1a over the values: cheap, deterministic across runs and platforms.
    std::uint64_t hash = 1469598103934665603ull;
    for (std::int32_t value : observation) {
      hash ^= static_cast<std::uint32_t>(value);
      hash *= 1099511628211ull;
    }
    return static_cast<std::size_t>(hash);
  }
};

// Words of 8 bytes a trivially copyable State takes in a snapshot.
template <class State>
constexpr std::size_t state_word_count() {
  return (sizeof(State) + sizeof(std::int64_t) - 1) / sizeof(std::int64_t);
}

class PLOTS_API Environment {
 public:
  virtual ~Environment() = default;

  // Number of discrete actions; valid actions are 0 .. num_actions() - 1.
  // Constant over the environment's life.
  virtual int num_actions() const = 0;

  // A short human name for an action, e.g. "left" or "press_thumb". Must be
  // defined for every valid action and stable across instances.
  virtual std::string action_name(Action action) const = 0;

  // Length of every observation this environment returns.
  virtual std::size_t observation_size() const = 0;

  // Puts the simulator in its initial state and returns the initial
  // observation. Must be callable any number of times; the result must be the
  // same every time.
  virtual Observation reset() = 0;

  // Applies one action and returns the next observation. Refuses an action
  // out of range with ActionOutOfRange before touching the state, so an
  // environment implementer cannot forget the check.
  Observation step(Action action) {
    Observation next;
    step_into(action, next);
    return next;
  }

  // step() writing the observation into `next`, whose storage the caller
  // owns and reuses: with an environment that overrides apply_into() a step
  // allocates nothing once `next` has observation_size() capacity. This is
  // what the EpisodeRunner calls on its hot path.
  void step_into(Action action, Observation& next) {
    if (action < 0 || action >= num_actions()) throw_action_out_of_range(action);
    apply_into(action, next);
  }

  // A text picture of the current state for people (`plots-run --render`).
  // The default says that the environment has none.
  static constexpr const char* kNoRendering = "(this environment has no rendering)\n";
  virtual std::string render() const { return kNoRendering; }

  // Snapshots: an optional capability that lets the runner start an episode
  // from the state after a matched prefix instead of reset() and a replay
  // of the prefix (the paper's episode count is unchanged: such an episode
  // is still one attempt a robot would start from reset; only the simulator
  // work drops, see LearnResult::simulator_steps). An environment offers it
  // by returning true here and overriding save_state() and restore_state().
  // The answer must be constant over the environment's life.
  virtual bool supports_snapshots() const { return false; }

  // Appends a description of the current state to `words` (any encoding the
  // environment likes; the runner only stores and hands it back). It must
  // capture everything that decides future observations and render(), and
  // must not change the state. Called after reset() or step(), never before
  // the first reset(). Only called when supports_snapshots(). The runner
  // keeps one snapshot per step of the matched prefix, so its memory is H
  // times a snapshot's size: keep snapshots small (the chain's is 2 words).
  virtual void save_state(std::vector<std::int64_t>& words) const;

  // Puts the simulator in the state that save_state() described in
  // `words[0 .. count)`, on this instance or another one made by the same
  // factory. Afterwards every action sequence must give exactly the
  // observations (and renderings) it gave after the save: restoring is as
  // good as resetting and replaying the actions that led there. Only
  // called when supports_snapshots(), with words this environment's
  // save_state() wrote.
  virtual void restore_state(const std::int64_t* words, std::size_t count);

 protected:
  // The transition, called by step() with a valid action. Must be
  // deterministic: its result depends only on the actions since reset().
  // An environment overrides exactly one of apply() (simple: return the
  // observation) and apply_into() (fast: write it into a reused buffer).
  // The defaults call each other's override.
  virtual Observation apply(Action action);

  // The transition writing the next observation into `next` (resized to
  // observation_size(); its old contents are garbage). The default calls
  // apply(), so environments written against apply() keep working.
  virtual void apply_into(Action action, Observation& next) { next = apply(action); }

 private:
  [[noreturn]] void throw_action_out_of_range(Action action) const;
  bool inside_default_apply_ = false;
};

// Helpers for save_state() and restore_state() of a state held in a
// trivially copyable struct: its bytes, padded to whole words.
template <class State>
void append_state_words(const State& state, std::vector<std::int64_t>& words) {
  static_assert(std::is_trivially_copyable<State>::value, "append_state_words needs a trivially copyable state");
  const std::size_t begin = words.size();
  words.resize(begin + state_word_count<State>());
  std::memcpy(words.data() + begin, &state, sizeof(State));
}

template <class State>
const std::int64_t* read_state_words(State& state, const std::int64_t* words) {
  static_assert(std::is_trivially_copyable<State>::value, "read_state_words needs a trivially copyable state");
  std::memcpy(static_cast<void*>(&state), words, sizeof(State));  // trivially copyable, so its bytes are its value
  return words + state_word_count<State>();
}

using EnvironmentFactory = std::function<std::unique_ptr<Environment>()>;

// Convenience for tests, demo recording and replay checks: runs `plan` from
// reset() and returns every observation, the initial one included.
PLOTS_API std::vector<Observation> rollout(Environment& environment, const std::vector<Action>& plan);

}  // namespace plots
