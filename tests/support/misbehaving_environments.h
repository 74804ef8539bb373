// Environments that misbehave on purpose, as a user's simulator might: for
// the tests of isolation (tests/core/benchmark/isolation_test.cpp, through
// the misbehaving plugin in tests/plugins/) and of --check
// (tests/conformance/). Each is a ladder: action 1 "up" climbs a rung,
// action 0 "stay" does not, the observation is the rung; the demonstration
// climbs four rungs. The fault strikes on the step taken from rung 2 (the
// third step of the demonstration), which learning reaches in its first
// episodes.
#pragma once

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "plots/plots.h"

namespace plots::testing {

enum class Misbehaviour { none, segfault, abort, throw_int, hang, nondeterministic };

class MisbehavingLadder final : public Environment {
 public:
  explicit MisbehavingLadder(Misbehaviour fault) : fault_(fault) {}

  int num_actions() const override { return 2; }
  std::string action_name(Action a) const override { return a == 0 ? "stay" : "up"; }
  std::size_t observation_size() const override { return 1; }
  Observation reset() override {
    rung_ = 0;
    return {rung_};
  }
  std::string render() const override { return "on rung " + std::to_string(rung_) + "\n"; }

 protected:
  Observation apply(Action a) override {
    if (rung_ == 2) strike();
    rung_ += a;
    return {rung_};
  }

 private:
  void strike() {
    switch (fault_) {
      case Misbehaviour::none: return;
      case Misbehaviour::segfault: std::raise(SIGSEGV); return;
      case Misbehaviour::abort: std::abort();
      case Misbehaviour::throw_int: throw 42;
      case Misbehaviour::hang:
        for (;;) std::this_thread::sleep_for(std::chrono::milliseconds(5));
      case Misbehaviour::nondeterministic:
        // Every other step from rung 2 (over the process) slips a rung.
        static std::atomic<int> calls{0};
        if (++calls % 2 == 0) rung_ -= 1;
        return;
    }
  }

  Misbehaviour fault_;
  int rung_ = 0;
};

struct MisbehavingEntry {
  const char* name;
  Misbehaviour fault;
};

inline const std::vector<MisbehavingEntry>& misbehaving_entries() {
  static const std::vector<MisbehavingEntry> entries = {
      {"misbehaving-good", Misbehaviour::none},         {"misbehaving-segfault", Misbehaviour::segfault},
      {"misbehaving-abort", Misbehaviour::abort},       {"misbehaving-throw", Misbehaviour::throw_int},
      {"misbehaving-hang", Misbehaviour::hang},         {"misbehaving-flaky", Misbehaviour::nondeterministic},
  };
  return entries;
}

// A kitchen behind a combination lock, for the checks that follow the
// demonstration: 4 actions, and the code's next digit advances `progress`
// (0..8) while any other action starts over at 0, so random plans seldom get
// past the first digits and only the demonstration's path (the code) goes
// deep. The observation is {progress, kettle}: the kettle's heat, shown
// once progress reaches 5. Entering the second digit boils the kettle. Each
// fault lies on the demonstration's path only:
// - flaky: the fourth digit fails to register one time in ten;
// - kettle_stays_hot: reset() forgets to cool the kettle, which shows only
//   three steps later;
// - cold_water: the seventh digit pours cold water into the hot kettle and
//   throws;
// - first_instance_differs: the first instance built shows the kettle at 7
//   (a per-instance quirk), every later one as it is.
enum class KitchenFault { none, flaky, kettle_stays_hot, cold_water, first_instance_differs };

class KitchenLock final : public Environment {
 public:
  static constexpr int kDigits = 8;
  static Action digit(std::size_t t) { return static_cast<Action>((3 * t + 1) % 4); }

  // `instances` counts the instances a factory built (null: not counted).
  KitchenLock(KitchenFault fault, std::shared_ptr<std::atomic<int>> instances) : fault_(fault) {
    if (instances) serial_ = ++*instances;
  }

  int num_actions() const override { return 4; }
  std::string action_name(Action a) const override { return "digit-" + std::to_string(a); }
  std::size_t observation_size() const override { return 2; }
  Observation reset() override {
    progress_ = 0;
    if (fault_ != KitchenFault::kettle_stays_hot) heat_ = 0;
    return observe();
  }
  std::string render() const override { return "lock at " + std::to_string(progress_) + "\n"; }

 protected:
  Observation apply(Action a) override {
    if (progress_ >= kDigits || a != digit(static_cast<std::size_t>(progress_))) {
      progress_ = 0;
      return observe();
    }
    if (fault_ == KitchenFault::cold_water && progress_ == 6) throw std::runtime_error("cold water poured into a hot kettle");
    if (fault_ == KitchenFault::flaky && progress_ == 3 && flake()) return observe();
    ++progress_;
    if (progress_ == 2) ++heat_;  // boiling
    return observe();
  }

 private:
  static bool flake() {
    static std::mt19937 rng(20190513);
    static std::mutex guard;
    std::lock_guard<std::mutex> lock(guard);
    return std::uniform_int_distribution<int>(0, 9)(rng) == 0;
  }
  Observation observe() const {
    int shown = progress_ >= 5 ? heat_ : 0;
    if (fault_ == KitchenFault::first_instance_differs && serial_ == 1 && progress_ >= 5) shown = 7;
    return {progress_, shown};
  }

  KitchenFault fault_;
  int serial_ = 0;
  int progress_ = 0;
  int heat_ = 0;
};

// The kitchen's demonstration: the code entered on a sound, fresh lock.
inline Demonstration kitchen_demo(const std::string& name) {
  KitchenLock expert(KitchenFault::none, nullptr);
  std::vector<Action> code;
  for (std::size_t t = 0; t < KitchenLock::kDigits; ++t) code.push_back(KitchenLock::digit(t));
  return record_demonstration(name, expert, code, {});
}

inline EnvironmentFactory kitchen_factory(KitchenFault fault) {
  auto instances = std::make_shared<std::atomic<int>>(0);
  return [fault, instances] { return std::make_unique<KitchenLock>(fault, instances); };
}

// Adds every misbehaving ladder to `registry`, each with its demo recorded
// on a well-behaved ladder.
inline void add_misbehaving_environments(Registry& registry) {
  for (const MisbehavingEntry& misbehaving : misbehaving_entries()) {
    EnvironmentEntry entry;
    entry.name = misbehaving.name;
    entry.description = "a ladder that misbehaves on purpose";
    const Misbehaviour fault = misbehaving.fault;
    entry.make = [fault] { return std::make_unique<MisbehavingLadder>(fault); };
    const std::string name = misbehaving.name;
    entry.record_demo = [name] {
      MisbehavingLadder expert(Misbehaviour::none);
      return record_demonstration(name, expert, std::vector<Action>{1, 1, 1, 1}, {});
    };
    entry.is_fixture = true;
    registry.add(std::move(entry));
  }
  const std::vector<std::pair<const char*, KitchenFault>> kitchens = {
      {"kitchen-sound", KitchenFault::none},
      {"kitchen-flaky", KitchenFault::flaky},
      {"kitchen-kettle-stays-hot", KitchenFault::kettle_stays_hot},
      {"kitchen-cold-water", KitchenFault::cold_water},
      {"kitchen-first-instance-differs", KitchenFault::first_instance_differs}};
  for (const auto& [name, fault] : kitchens) {
    EnvironmentEntry entry;
    entry.name = name;
    entry.description = "a kitchen behind a combination lock that misbehaves on purpose";
    entry.make = kitchen_factory(fault);
    const std::string label = name;
    entry.record_demo = [label] { return kitchen_demo(label); };
    entry.is_fixture = true;
    registry.add(std::move(entry));
  }
}

}  // namespace plots::testing
