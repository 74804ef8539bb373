// Internal (docs/developer-guide.md, "Public and internal"): PLOTS-Auto's record of the
// simulator's answers, a member of PlotsAuto (plots/agents/auto.h), so its
// layout is installed; its functions are not exported (implemented in
// src/core/agents/auto.cpp, tested by linking the agents layer).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "plots/environment.h"

namespace plots {

// What the simulator answered in this run: from the observation seen at a
// step, an action gave a next observation, and whether that was the
// demonstrated one. The demonstration is fixed, so two facts are exact:
// after a match the next observation IS the demonstrated one at that step,
// after a mismatch it is NOT. Only the prediction "the same observation and
// action give the same next observation" assumes a Markov domain; when one
// pair is seen to give two different next observations the domain aliases
// there, and the pair predicts nothing from then on.
class TransitionMemory {
 public:
  enum class Prediction { unknown, matches, fails };

  // Forgets everything (a new task).
  void clear();
  // The observation before acting at `step` (the reset one at step 0).
  void see(std::size_t step, const Observation& observation);
  // The outcome of `action`, taken at `step` from the observation last seen.
  void record(std::size_t step, Action action, const Observation& next, bool matched);

  // What taking `action` at `step` from the observation last seen should
  // give: matches when it is known to lead to the demonstrated observation
  // of step + 1, fails when it is known to lead elsewhere (the demonstrated
  // one is known and differs, or this one was already rejected at that
  // step), unknown otherwise or when the pair has been seen aliased.
  Prediction predict(std::size_t step, Action action) const;
  // The first action, by index, not marked in `failed` that predict() says
  // matches.
  std::optional<Action> known_to_match(std::size_t step, const std::vector<bool>& failed) const;
  // The actions that matched earlier from the observation last seen (at
  // any step), in the order they first did, the first not marked in
  // `failed` and not predicted to fail: what the demonstrator did the last
  // times it stood here.
  std::optional<Action> earlier_choice(std::size_t step, const std::vector<bool>& failed) const;

  // Distinct (observation, action) pairs answered.
  std::size_t pairs() const { return transitions_.size(); }
  // Pairs seen giving two different next observations (aliasing).
  long long aliased_pairs() const { return aliased_pairs_; }

 private:
  static constexpr std::uint32_t kUnknown = 0xffffffffu;
  struct Outcome {
    std::uint32_t next = kUnknown;
    bool aliased = false;
  };
  struct ObservationHash {
    std::size_t operator()(const Observation& observation) const;
  };

  std::uint32_t intern(const Observation& observation);
  static std::uint64_t pair_key(std::uint32_t observation, Action action);
  static std::uint64_t step_key(std::size_t step, std::uint32_t observation);
  std::uint32_t demonstrated(std::size_t step) const {
    return step < demonstrated_.size() ? demonstrated_[step] : kUnknown;
  }

  std::unordered_map<Observation, std::uint32_t, ObservationHash> ids_;
  std::uint32_t current_ = kUnknown;                 // the observation last seen
  std::vector<std::uint32_t> demonstrated_;          // by step, kUnknown where not yet matched
  std::unordered_set<std::uint64_t> rejected_;       // step_key(step, o): o is not the demo's at step
  std::unordered_map<std::uint64_t, Outcome> transitions_;
  std::unordered_map<std::uint32_t, std::vector<Action>> matched_from_;  // observation -> actions that matched
  long long aliased_pairs_ = 0;
};

}  // namespace plots
