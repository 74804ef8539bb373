#include <algorithm>
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

#include "plots/baselines/tabular.h"
#include "plots/errors.h"
#include "plots/registry.h"

namespace plots {

std::string describe(StateKey key) {
  switch (key) {
    case StateKey::observation: return "observation";
    case StateKey::step: return "step";
    case StateKey::action_history: return "action history";
  }
  return "unknown";
}

namespace {

// What one state's table says about one action: not tried yet, left the
// demonstrated trajectory (the one terminal state every off-trajectory
// observation is grouped into, reward 0), or matched (reward 1) and led to
// the state with this index.
constexpr std::int32_t kUntried = -2;
constexpr std::int32_t kTerminal = -1;

constexpr int kMaskedActions = 64;

struct StateRow {
  std::vector<std::int32_t> successor;  // per action
  int untried = 0;
  int matched = 0;  // actions whose successor is a state (entries are written once)
  // With at most kMaskedActions actions, bit a is set while action a is
  // untried, and once it has matched: the n-th untried or matching action
  // is then found without a scan whose every test branches on the table.
  std::uint64_t untried_mask = 0;
  std::uint64_t matched_mask = 0;
};

// The index of the n-th set bit of `mask` (0-based, from bit 0), which has
// more than n.
int nth_set_bit(std::uint64_t mask, std::size_t n) {
  for (; n > 0; --n) mask &= mask - 1;
  return __builtin_ctzll(mask);
}

// RMax+'s cached values V(state, t), by a 64-bit key of the pair
// (state * (H + 1) + t): keys below kDenseKeys, which are all the keys of a
// small model such as Piano's, index an array directly; the others go to an
// open-addressing table with linear probing in a power of two
// (std::unordered_map spent a division and a pointer chase a lookup, a
// tenth of a Piano run's CPU, where an episode is three steps and every
// step asks).
template <class Value>
class ValueTable {
 public:
  const Value* find(std::uint64_t key) const {
    if (key < kDenseKeys) {
      return key < dense_.size() && dense_[key].present ? &dense_[key].value : nullptr;
    }
    if (slots_.empty()) return nullptr;
    for (std::size_t i = home(key);; i = (i + 1) & mask()) {
      if (slots_[i].key == key) return &slots_[i].value;
      if (slots_[i].key == kEmpty) return nullptr;
    }
  }
  void store(std::uint64_t key, const Value& value) {
    if (key < kDenseKeys) {
      if (key >= dense_.size()) dense_.resize(std::max<std::size_t>(key + 1, 2 * dense_.size()));
      dense_[key] = DenseSlot{value, true};
      return;
    }
    if (2 * (used_ + 1) > slots_.size()) grow();
    std::size_t i = home(key);
    while (slots_[i].key != key && slots_[i].key != kEmpty) i = (i + 1) & mask();
    if (slots_[i].key == kEmpty) ++used_;
    slots_[i] = Slot{key, value};
  }
  void clear() {
    dense_.clear();
    slots_.clear();
    used_ = 0;
    shift_ = 64;
  }

 private:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};  // no key reaches it
  // At most 64 Ki slots of a few words, grown only as far as the largest key
  // stored: a long plan's keys (its states number about H) are almost all
  // above it.
  static constexpr std::uint64_t kDenseKeys = std::uint64_t{1} << 16;
  struct DenseSlot {
    Value value{};
    bool present = false;
  };
  struct Slot {
    std::uint64_t key;
    Value value;
  };
  std::size_t mask() const { return slots_.size() - 1; }
  // Fibonacci hashing: the key's high product bits, since keys of one state
  // are consecutive.
  std::size_t home(std::uint64_t key) const {
    return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> shift_) & mask();
  }
  void grow() {
    std::vector<Slot> old;
    old.swap(slots_);
    const std::size_t size = old.empty() ? 64 : 2 * old.size();
    slots_.assign(size, Slot{kEmpty, Value{}});
    shift_ = 64;
    for (std::size_t s = size; s > 1; s >>= 1) --shift_;
    used_ = 0;
    for (const Slot& slot : old) {
      if (slot.key != kEmpty) store(slot.key, slot.value);
    }
  }

  std::vector<DenseSlot> dense_;
  std::vector<Slot> slots_;
  std::size_t used_ = 0;
  unsigned shift_ = 64;
};

StateKey finer(StateKey key) { return key == StateKey::observation ? StateKey::step : StateKey::action_history; }

}  // namespace

struct TabularAgent::Model {
  TabularRule rule = TabularRule::rmax;
  StateKey first_key = StateKey::observation;
  KeyRefinement refinement = KeyRefinement::none;
  StateKey key = StateKey::observation;
  int num_actions = 0;
  std::size_t horizon = 0;

  std::vector<StateRow> states;
  std::unordered_map<Observation, std::int32_t, ObservationHash> state_of_observation;  // key: observation
  std::vector<const Observation*> observation_of_state;  // key: observation; points into the map's keys
  std::vector<std::int32_t> state_of_step;                                            // key: step
  // Key observation: the state of the trajectory's observation at each
  // step, once seen (-1: not yet). Every episode that reaches step t on the
  // trajectory sees the same observation there (a match is the
  // demonstration's observation, by the runner's verdict), so after the
  // first time the step's state needs no hashing of the observation, and a
  // known successor no comparison of it.
  std::vector<std::int32_t> state_at_step;
  std::int32_t root = -1;     // the state at step 0, once known
  std::int32_t current = -1;  // the state the current episode stands in

  // Everything seen, kept while the key can still be refined (only under
  // KeyRefinement::on_contradiction) so the tables can be rebuilt under a
  // finer key: the observation at each step of the trajectory (the same in
  // every episode that got there, since it matched the demonstration) and
  // every episode's actions, all of which matched except possibly the last.
  // An episode is logged as how many first actions it shares with the one
  // before it and the actions after those, so the log grows with the new
  // actions, not with the steps (an episode that replays a matched prefix
  // of H/2 actions adds a few words, not H/2).
  struct LoggedEpisode {
    std::size_t shared = 0;     // its first actions that are the previous episode's
    std::size_t new_begin = 0;  // where its other actions start in logged_actions
    bool last_matched = false;
  };
  bool logging = true;
  std::vector<Observation> trajectory;
  std::vector<bool> trajectory_known;
  std::vector<LoggedEpisode> logged_episodes;
  std::vector<Action> logged_actions;
  // The current episode's actions so far, followed by the previous
  // episode's beyond them; `sharing` while the current one still repeats it.
  std::vector<Action> recent_actions;
  std::size_t previous_length = 0;
  std::size_t current_length = 0;
  bool sharing = true;
  std::vector<Action> replayed_actions;  // scratch for rebuild()

  void log_episode_start() {
    logged_episodes.push_back(LoggedEpisode{0, logged_actions.size(), false});
    previous_length = current_length;
    current_length = 0;
    sharing = true;
  }

  void log_step(std::size_t step, Action action, bool matched) {
    LoggedEpisode& episode = logged_episodes.back();
    if (sharing && step < previous_length && recent_actions[step] == action) {
      ++episode.shared;
    } else {
      sharing = false;
      recent_actions.resize(step);
      recent_actions.push_back(action);
      logged_actions.push_back(action);
    }
    current_length = step + 1;
    episode.last_matched = matched;
  }

  // RMax+ values V(state, t). A value below the most still obtainable
  // (H - t) means no untried action is reachable within the horizon, so it
  // can never change and is kept; others hold while the model is unchanged.
  struct CachedValue {
    long value;
    std::uint64_t model_version;
    bool permanent;
  };
  ValueTable<CachedValue> value_cache;
  std::uint64_t model_version = 0;

  std::vector<Action> candidates;  // scratch for choose()

  // The last episode's matched path: the state at each depth, the root
  // first (its length less one is the path's; the actions themselves are
  // the runner's to repeat). The first `forced_depth` states of
  // it leave no choice (forced()); a state once forced stays forced, since
  // table entries are never revised, so the depth only grows until the
  // tables are rebuilt. An episode repeats those steps (repeated_steps())
  // and owes the runner's generator the draws it skipped there.
  std::vector<std::int32_t> path_states;
  // path_contradictions[t]: contradictions counted in the path's first t
  // steps (a repeated step would count its contradiction again).
  std::vector<long long> path_contradictions;
  std::size_t forced_depth = 0;
  std::size_t skipped_draws = 0;
  // Every choice draws from `draws`, keyed by one draw from the runner's
  // generator at the run's first step, so a seed still fixes the run. A
  // repeated step owes the stream the draw choosing it would have made;
  // CounterRng skips them in O(1), where the runner's std::mt19937_64 takes
  // O(n) for n (about (k-1) H^2 / 2 over a run: quadratic CPU in H).
  CounterRng draws;
  bool draws_keyed = false;
  bool path_known = false;  // false from a rebuild until the next episode's reset

  long long refinements = 0;
  long long contradictions = 0;
  long long known_state_actions = 0;

  std::int32_t new_state() {
    const std::uint64_t all = num_actions >= kMaskedActions ? ~std::uint64_t{0} : (std::uint64_t{1} << num_actions) - 1;
    states.push_back(StateRow{std::vector<std::int32_t>(static_cast<std::size_t>(num_actions), kUntried), num_actions, 0,
                              all, 0});
    return static_cast<std::int32_t>(states.size() - 1);
  }

  // The state of the trajectory at `step`, whose observation is
  // `observation`, under the observation or step key; created if new.
  std::int32_t trajectory_state(std::size_t step, const Observation& observation) {
    if (key == StateKey::observation) {
      if (state_at_step[step] >= 0) return state_at_step[step];
      auto [it, fresh] = state_of_observation.try_emplace(observation, -1);
      if (fresh) {
        it->second = new_state();
        observation_of_state.resize(states.size(), nullptr);
        observation_of_state[static_cast<std::size_t>(it->second)] = &it->first;  // map nodes do not move
      }
      state_at_step[step] = it->second;
      return it->second;
    }
    if (state_of_step[step] < 0) state_of_step[step] = new_state();
    return state_of_step[step];
  }

  // `initial` (the reset observation) matters only under the observation key.
  std::int32_t make_root(const Observation& initial) {
    if (key == StateKey::action_history) return new_state();
    return trajectory_state(0, initial);
  }

  enum class Fit { consistent, contradiction };

  // Records that `action` at `step` in `state` matched (leading to `next`)
  // or left the trajectory. Returns the successor state, or a contradiction
  // if the table already says otherwise.
  std::pair<Fit, std::int32_t> record(std::int32_t state, std::size_t step, Action action, bool matched,
                                      const Observation& next) {
    const std::size_t a = static_cast<std::size_t>(action);
    const std::int32_t known = states[static_cast<std::size_t>(state)].successor[a];
    if (known == kUntried) {
      std::int32_t successor = kTerminal;
      if (matched) successor = key == StateKey::action_history ? new_state() : trajectory_state(step + 1, next);
      StateRow& row = states[static_cast<std::size_t>(state)];  // new_state() may have moved the rows
      row.successor[a] = successor;
      --row.untried;
      if (successor >= 0) ++row.matched;
      if (num_actions <= kMaskedActions) {
        row.untried_mask &= ~(std::uint64_t{1} << a);
        if (successor >= 0) row.matched_mask |= std::uint64_t{1} << a;
      }
      ++known_state_actions;
      ++model_version;
      return {Fit::consistent, successor};
    }
    if (!matched) return {known == kTerminal ? Fit::consistent : Fit::contradiction, kTerminal};
    if (known == kTerminal) return {Fit::contradiction, kTerminal};
    if (key == StateKey::observation) {
      // The same observation and action led elsewhere? The state of the
      // trajectory's observation at this step, once known, answers without
      // comparing observations.
      const std::int32_t expected = state_at_step[step + 1];
      const bool differs = expected >= 0 ? known != expected
                                         : *observation_of_state[static_cast<std::size_t>(known)] != next;
      if (differs) return {Fit::contradiction, kTerminal};
    }
    return {Fit::consistent, known};
  }

  // Rebuilds the tables from the log under `key`, moving to finer keys while
  // the log contradicts the key. Leaves `current` at the state the last
  // logged episode reached.
  void rebuild() {
    for (;;) {
      states.clear();
      state_of_observation.clear();
      observation_of_state.clear();
      state_at_step.assign(horizon + 1, -1);
      state_of_step.assign(horizon + 1, -1);
      value_cache.clear();
      ++model_version;
      known_state_actions = 0;
      forced_depth = 0;  // the states are new
      path_known = false;
      root = make_root(trajectory[0]);

      bool contradicted = false;
      std::int32_t state = root;
      for (std::size_t e = 0; e < logged_episodes.size() && !contradicted; ++e) {
        const LoggedEpisode& episode = logged_episodes[e];
        const std::size_t end = e + 1 < logged_episodes.size() ? logged_episodes[e + 1].new_begin : logged_actions.size();
        replayed_actions.resize(episode.shared);  // what it shares with the episode before
        replayed_actions.insert(replayed_actions.end(),
                                logged_actions.begin() + static_cast<std::ptrdiff_t>(episode.new_begin),
                                logged_actions.begin() + static_cast<std::ptrdiff_t>(end));
        state = root;
        for (std::size_t step = 0; step < replayed_actions.size(); ++step) {
          const bool matched = step + 1 < replayed_actions.size() || episode.last_matched;
          static const Observation kNone;
          auto [fit, successor] =
              record(state, step, replayed_actions[step], matched, matched ? trajectory[step + 1] : kNone);
          if (fit == Fit::contradiction) {
            contradicted = true;
            break;
          }
          if (matched) state = successor;
        }
      }
      if (!contradicted) {
        current = state;
        break;
      }
      ++contradictions;
      refine_key();
    }
    if (key == StateKey::action_history) stop_logging();
  }

  // Under the action-history key a contradiction cannot be the key's fault.
  [[noreturn]] static void nondeterministic_environment() {
    throw EnvironmentContractError(
        "tabular baseline: the same actions from reset gave different outcomes; the environment is not deterministic");
  }

  void refine_key() {
    if (key == StateKey::action_history) nondeterministic_environment();
    key = finer(key);
    ++refinements;
  }

  // Whether the table is exact enough that "no plan reaches the end" is a
  // proof: under the action history it is; under a coarser key only if the
  // agent will refine before trusting it.
  bool may_conclude_no_plan() const {
    return key == StateKey::action_history || refinement == KeyRefinement::on_contradiction;
  }

  // Without refinement, or under the action-history key where no further
  // refinement is possible, the log is not needed.
  void stop_logging() {
    logging = false;
    std::vector<LoggedEpisode>().swap(logged_episodes);
    std::vector<Action>().swap(logged_actions);
    std::vector<Action>().swap(recent_actions);
    std::vector<Action>().swap(replayed_actions);
    std::vector<Observation>().swap(trajectory);
    std::vector<bool>().swap(trajectory_known);
  }

  // RMax+'s optimistic value of standing in `state` at `step`: the reward
  // still obtainable if every untried action paid 1 on every remaining step
  // (H - t), otherwise the best through known matches. A depth-first search
  // over the model with its own stack, not the call stack: a plan of
  // 300,000 steps is 300,000 levels deep.
  long value(std::int32_t state, std::size_t step) {
    long known = 0;
    if (settled_value(state, step, known)) return known;
    value_stack.clear();
    value_stack.push_back(ValueFrame{state, step, 0, 0});
    for (;;) {
      ValueFrame& frame = value_stack.back();
      const long most = static_cast<long>(horizon - frame.step);
      const std::vector<std::int32_t>& successors = states[static_cast<std::size_t>(frame.state)].successor;
      bool descended = false;
      while (frame.next_action < successors.size() && frame.best != most) {
        const std::int32_t successor = successors[frame.next_action++];
        if (successor < 0) continue;
        long successor_value = 0;
        if (settled_value(successor, frame.step + 1, successor_value)) {
          frame.best = std::max(frame.best, 1 + successor_value);
          continue;
        }
        value_stack.push_back(ValueFrame{successor, frame.step + 1, 0, 0});  // invalidates `frame`
        descended = true;
        break;
      }
      if (descended) continue;
      const long best = frame.best;
      value_cache.store(cache_key(frame.state, frame.step), CachedValue{best, model_version, best < most});
      value_stack.pop_back();
      if (value_stack.empty()) return best;
      value_stack.back().best = std::max(value_stack.back().best, 1 + best);
    }
  }

  std::uint64_t cache_key(std::int32_t state, std::size_t step) const {
    return static_cast<std::uint64_t>(state) * (horizon + 1) + step;
  }

  // The value of `state` at `step` when it needs no search (past the
  // horizon, an untried action, a valid cached value): true and `value`.
  bool settled_value(std::int32_t state, std::size_t step, long& value_out) const {
    if (step >= horizon) {
      value_out = 0;
      return true;
    }
    if (states[static_cast<std::size_t>(state)].untried > 0) {
      value_out = static_cast<long>(horizon - step);
      return true;
    }
    if (const CachedValue* cached = value_cache.find(cache_key(state, step));
        cached != nullptr && (cached->permanent || cached->model_version == model_version)) {
      value_out = cached->value;
      return true;
    }
    return false;
  }

  struct ValueFrame {
    std::int32_t state;
    std::size_t step;
    std::size_t next_action;  // the next successor to look at
    long best;                // the best value through the successors seen so far
  };
  std::vector<ValueFrame> value_stack;  // scratch for value()

  // Whether `state` leaves no choice: every action tried and exactly one
  // matched. choose() then takes that action with a single draw of
  // uniform_index(draws, 1), which is one draws() call.
  bool forced(std::int32_t state) const {
    const StateRow& row = states[static_cast<std::size_t>(state)];
    return row.untried == 0 && row.matched == 1;
  }

  // The `index`-th action (0-based, ascending) whose successor passes
  // `keep`, whose actions are the set bits of `mask` when the row keeps
  // masks; one must exist.
  template <class Keep>
  Action nth_action(const StateRow& row, std::uint64_t mask, std::size_t index, Keep keep) const {
    if (num_actions <= kMaskedActions) return static_cast<Action>(nth_set_bit(mask, index));
    for (Action a = 0;; ++a) {
      if (keep(row.successor[static_cast<std::size_t>(a)]) && index-- == 0) return a;
    }
  }

  // Draws uniformly among the candidate actions, ascending, as
  // candidates[uniform_index(rng, count)] would; the candidates are counted
  // and the winner found by a scan, so the common choices build no list.
  Action choose(std::size_t step, CounterRng& rng) {
    const StateRow& row = states[static_cast<std::size_t>(current)];
    auto untried = [](std::int32_t successor) { return successor == kUntried; };
    auto matched = [](std::int32_t successor) { return successor >= 0; };
    if (row.untried > 0) {
      // RMax+: an untried action's value H - t is the most possible, and
      // ties go to it. UCB+: an unpulled arm's bound is infinite.
      return nth_action(row, row.untried_mask, uniform_index(rng, static_cast<std::size_t>(row.untried)), untried);
    }
    const auto matching_count = static_cast<std::size_t>(row.matched);
    // A state where, as far as the table knows, every action leaves the
    // trajectory: any choice is as good (and the episode ends).
    if (matching_count == 0) return static_cast<Action>(uniform_index(rng, static_cast<std::size_t>(num_actions)));
    // UCB+: every interval has shrunk to its single observed reward, so the
    // best arms are those that matched; so are RMax+'s when there is one
    // (computing its value would cost a walk down the plan).
    if (rule == TabularRule::ucb || matching_count == 1) {
      return nth_action(row, row.matched_mask, uniform_index(rng, matching_count), matched);
    }
    // RMax+ between several matching actions: the best values.
    candidates.clear();
    long best = -1;
    for (Action a = 0; a < num_actions; ++a) {
      const std::int32_t successor = row.successor[static_cast<std::size_t>(a)];
      if (successor < 0) continue;
      const long q = 1 + value(successor, step + 1);
      if (q > best) {
        best = q;
        candidates.clear();
      }
      if (q == best) candidates.push_back(a);
    }
    return candidates[uniform_index(rng, candidates.size())];
  }
};

TabularAgent::TabularAgent(TabularRule rule, StateKey first_key, KeyRefinement refinement)
    : model_(std::make_unique<Model>()) {
  model_->rule = rule;
  model_->first_key = first_key;
  model_->refinement = refinement;
}

TabularAgent::~TabularAgent() = default;

void TabularAgent::start(const Task& task) {
  if (task.num_actions <= 0) throw InputError("tabular baseline: the environment has no actions");
  Model& m = *model_;
  const TabularRule rule = m.rule;
  const StateKey first_key = m.first_key;
  const KeyRefinement refinement = m.refinement;
  m = Model{};
  m.rule = rule;
  m.first_key = first_key;
  m.refinement = refinement;
  m.key = first_key;
  m.num_actions = task.num_actions;
  m.horizon = task.horizon;
  m.state_of_step.assign(m.horizon + 1, -1);
  m.state_at_step.assign(m.horizon + 1, -1);
  m.trajectory.assign(m.horizon + 1, Observation{});
  m.trajectory_known.assign(m.horizon + 1, false);
  // Under the observation key the root waits for the first observation.
  if (m.key != StateKey::observation) m.root = m.make_root(Observation{});
  if (m.key == StateKey::action_history || m.refinement == KeyRefinement::none) m.stop_logging();
}

bool TabularAgent::begin_episode() {
  Model& m = *model_;
  if (m.root >= 0 && m.may_conclude_no_plan()) {
    // The table says no plan reaches the end. Under a coarse key that may be
    // the key's fault (aliased states), so refine; under the action history
    // it is a proof. The paper's agents (no refinement) never look: they
    // play on by their table until the budget ends the run.
    while (m.value(m.root, 0) < static_cast<long>(m.horizon)) {
      if (m.key == StateKey::action_history) return false;
      m.refine_key();
      m.rebuild();
    }
  }
  m.current = m.root;
  if (m.logging) m.log_episode_start();
  return true;
}

std::size_t TabularAgent::repeated_steps() {
  Model& m = *model_;
  // While the log is kept (for a rebuild under a finer key) every step is
  // logged as it is proposed, so nothing is repeated.
  if (m.logging || !m.path_known) return 0;
  const std::size_t path_length = m.path_states.size() - 1;
  m.forced_depth = std::min(m.forced_depth, path_length);
  while (m.forced_depth < path_length && m.forced(m.path_states[m.forced_depth])) ++m.forced_depth;
  m.path_states.resize(m.forced_depth + 1);
  m.path_contradictions.resize(m.forced_depth + 1);
  m.contradictions += m.path_contradictions.back();
  m.skipped_draws = m.forced_depth;
  return m.forced_depth;
}

Action TabularAgent::propose(std::size_t step, const Observation& observation, Rng& rng) {
  Model& m = *model_;
  if (!m.draws_keyed) {
    m.draws = CounterRng(rng());
    m.draws_keyed = true;
  }
  if (step == 0) {
    if (m.logging && !m.trajectory_known[0]) {
      m.trajectory[0] = observation;
      m.trajectory_known[0] = true;
    }
    if (m.root < 0) m.root = m.make_root(observation);
    m.current = m.root;
    m.path_states.assign(1, m.root);
    m.path_contradictions.assign(1, 0);
    m.path_known = true;
  } else if (m.skipped_draws > 0) {
    // The runner took the forced steps for us: stand where they lead and
    // draw what choosing them would have drawn, so the run is the same.
    m.current = m.path_states[step];
    m.draws.discard(m.skipped_draws);
  }
  m.skipped_draws = 0;
  return m.choose(step, m.draws);
}

void TabularAgent::observe(std::size_t step, Action action, const Observation& next, bool matched) {
  Model& m = *model_;
  if (m.logging) {
    m.log_step(step, action, matched);
    if (matched && !m.trajectory_known[step + 1]) {
      m.trajectory[step + 1] = next;
      m.trajectory_known[step + 1] = true;
    }
  }
  auto [fit, successor] = m.record(m.current, step, action, matched, next);
  const long long contradictions_before = m.contradictions;
  if (fit == Model::Fit::contradiction) {
    ++m.contradictions;
    if (m.refinement == KeyRefinement::on_contradiction) {
      m.refine_key();
      m.rebuild();  // replays this episode too, so `current` is where it now stands
      return;
    }
    if (m.key == StateKey::action_history) Model::nondeterministic_environment();
    // R-max with m = 1: the entry keeps its first outcome. The episode goes
    // on (after a match) from the state of the observation actually reached.
    if (matched) m.current = m.trajectory_state(step + 1, next);
  } else if (matched) {
    m.current = successor;
  }
  if (matched && m.path_known) {
    m.path_states.push_back(m.current);
    m.path_contradictions.push_back(m.path_contradictions.back() + (m.contradictions - contradictions_before));
  }
}

AgentStats TabularAgent::stats() const {
  const Model& m = *model_;
  return {{"state_key_level", static_cast<long long>(m.key)},
          {"state_key_refinements", m.refinements},
          {"contradictions", m.contradictions},
          {"model_states", static_cast<long long>(m.states.size())},
          {"known_state_actions", m.known_state_actions}};
}

StateKey TabularAgent::state_key() const { return model_->key; }

KeyRefinement TabularAgent::refinement() const { return model_->refinement; }

namespace registrars {

void register_tabular_baselines(Registry& registry) {
  registry.add(AgentEntry{"rmax",
                          "RMax+ (paper baseline): tabular model-based, optimistic untried actions, plans through its "
                          "model; states are observations",
                          [](const Parameters&) { return std::make_unique<TabularAgent>(TabularRule::rmax); },
                          /*parameters=*/{}, /*needs=*/{}, /*table1_column=*/5,
                          /*benchmarked_by_default=*/true, AgentFamily::model_based});
  registry.add(AgentEntry{"ucb",
                          "UCB+ (paper baseline): one bandit per observed state, every arm once, then the best",
                          [](const Parameters&) { return std::make_unique<TabularAgent>(TabularRule::ucb); },
                          /*parameters=*/{}, /*needs=*/{}, /*table1_column=*/6,
                          /*benchmarked_by_default=*/true, AgentFamily::model_based});
  // Ours, not a Table 1 column: benchmarks run it only when named, so the
  // default run stays the paper's table.
  registry.add(AgentEntry{"rmax-history",
                          "RMax+ with a refined state key (ours, not the paper's): observation, then step, then action "
                          "history whenever an outcome shows the key is not a state",
                          [](const Parameters&) {
                            return std::make_unique<TabularAgent>(TabularRule::rmax, StateKey::observation,
                                                                  KeyRefinement::on_contradiction);
                          },
                          /*parameters=*/{}, /*needs=*/{}, /*table1_column=*/std::nullopt,
                          /*benchmarked_by_default=*/false, AgentFamily::model_based});
}

}  // namespace registrars
}  // namespace plots
