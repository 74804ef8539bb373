// Internal (docs/developer-guide.md, "Public and internal"): PLOTS-Auto's record of the
// simulator's answers, a member of PlotsAuto (plots/agents/auto.h), so its
// layout is installed; its functions are not exported (implemented in
// src/core/agents/auto.cpp, tested by linking the agents layer).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "plots/environment.h"

namespace plots {

namespace detail {

// An open-addressing hash table (linear probing) from 64-bit keys to small
// values: the memory adds an entry for nearly every step it hears, and one
// flat array costs no allocation per entry and is freed in one piece,
// where node-based maps spent more time allocating and freeing than
// looking up.
template <typename Value>
class FlatTable64 {
 public:
  // The entry of `key`, added with `fresh` if there was none, and whether
  // it was added. The pointer is valid until the next insertion.
  std::pair<Value*, bool> try_emplace(std::uint64_t key, const Value& fresh) {
    if (2 * (size_ + 1) > slots_.size()) grow();
    std::size_t i = home(key);
    while (slots_[i].used) {
      if (slots_[i].key == key) return {&slots_[i].value, false};
      i = (i + 1) & (slots_.size() - 1);
    }
    slots_[i] = Slot{key, fresh, true};
    ++size_;
    return {&slots_[i].value, true};
  }
  const Value* find(std::uint64_t key) const {
    if (slots_.empty()) return nullptr;
    for (std::size_t i = home(key);; i = (i + 1) & (slots_.size() - 1)) {
      if (!slots_[i].used) return nullptr;
      if (slots_[i].key == key) return &slots_[i].value;
    }
  }
  Value* find(std::uint64_t key) {
    return const_cast<Value*>(static_cast<const FlatTable64&>(*this).find(key));
  }
  std::size_t size() const { return size_; }

 private:
  struct Slot {
    std::uint64_t key = 0;
    Value value{};
    bool used = false;
  };
  std::size_t home(std::uint64_t key) const {
    std::uint64_t z = key + 0x9e3779b97f4a7c15ull;  // splitmix64's finaliser spreads nearby keys
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return static_cast<std::size_t>(z ^ (z >> 31)) & (slots_.size() - 1);
  }
  void grow() {
    std::vector<Slot> old(slots_.empty() ? 16 : 2 * slots_.size());
    old.swap(slots_);
    size_ = 0;
    for (const Slot& slot : old) {
      if (slot.used) try_emplace(slot.key, slot.value);
    }
  }

  std::vector<Slot> slots_;  // a power of two long, at most half full
  std::size_t size_ = 0;
};

}  // namespace detail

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
  // The actions that matched from one observation, as a list through
  // choices_ in the order they first did.
  struct ChoiceList {
    std::uint32_t first = kUnknown;
    std::uint32_t last = kUnknown;
  };
  struct Choice {
    Action action = 0;
    std::uint32_t next = kUnknown;
  };

  static std::uint64_t hash_of(const Observation& observation);
  // The observation's id: its place in observation_start_, a new one if
  // it was not seen before.
  std::uint32_t intern(const Observation& observation);
  static std::uint64_t pair_key(std::uint32_t observation, Action action);
  static std::uint64_t step_key(std::size_t step, std::uint32_t observation);
  std::uint32_t demonstrated(std::size_t step) const {
    return step < demonstrated_.size() ? demonstrated_[step] : kUnknown;
  }

  // The distinct observations, by id: observation id's values are
  // observation_values_[observation_start_[id], observation_start_[id + 1]).
  std::vector<std::int32_t> observation_values_;
  std::vector<std::uint32_t> observation_start_{0};
  // By the hash of an observation's values, the newest id with that hash;
  // same_hash_[id], the next older one (kUnknown after the oldest).
  detail::FlatTable64<std::uint32_t> ids_;
  std::vector<std::uint32_t> same_hash_;
  std::uint32_t current_ = kUnknown;                 // the observation last seen
  std::vector<std::uint32_t> demonstrated_;          // by step, kUnknown where not yet matched
  detail::FlatTable64<bool> rejected_;               // step_key(step, o) present: o is not the demo's at step
  detail::FlatTable64<Outcome> transitions_;
  detail::FlatTable64<ChoiceList> matched_from_;     // observation -> the actions that matched from it
  std::vector<Choice> choices_;
  long long aliased_pairs_ = 0;
};

}  // namespace plots
