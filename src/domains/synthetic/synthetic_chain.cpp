#include "plots/domains/synthetic_chain.h"

#include <map>

#include "plots/registry.h"
#include "plots/rng.h"

namespace plots {

SyntheticChain::SyntheticChain(ChainSpec spec) : spec_(std::move(spec)) {
  if (spec_.num_actions < 2) throw InputError("synthetic chain: needs at least 2 actions");
  Rng rng = make_rng(spec_.seed, kEnvironmentStream);
  auto random_action = [&] { return static_cast<Action>(uniform_index(rng, static_cast<std::size_t>(spec_.num_actions))); };

  if (spec_.sketch.empty()) {
    if (spec_.horizon == 0) throw InputError("synthetic chain: horizon must be positive");
    for (std::size_t t = 0; t < spec_.horizon; ++t) correct_.push_back(random_action());
  } else {
    if (spec_.min_subtask_length == 0 || spec_.max_subtask_length < spec_.min_subtask_length) {
      throw InputError("synthetic chain: subtask lengths must satisfy 1 <= min <= max");
    }
    std::map<std::string, std::vector<Action>> subtask_actions;
    std::vector<std::size_t> alignment;
    for (const std::string& label : spec_.sketch) {
      auto [it, fresh] = subtask_actions.try_emplace(label);
      if (fresh) {
        const std::size_t span = spec_.max_subtask_length - spec_.min_subtask_length + 1;
        const std::size_t length = spec_.min_subtask_length + uniform_index(rng, span);
        for (std::size_t i = 0; i < length; ++i) it->second.push_back(random_action());
      }
      alignment.push_back(correct_.size());
      correct_.insert(correct_.end(), it->second.begin(), it->second.end());
    }
    structure_.sketch = spec_.sketch;
    structure_.alignment = alignment;
  }

  decoy_.assign(correct_.size(), -1);
  if (spec_.alias_every > 0) {
    if (spec_.alias_depth == 0) throw InputError("synthetic chain: alias_depth must be positive");
    for (std::size_t t = spec_.alias_every - 1; t + spec_.alias_depth < correct_.size(); t += spec_.alias_every) {
      Action decoy = random_action();
      while (decoy == correct_[t]) decoy = random_action();
      decoy_[t] = decoy;
    }
  }
}

std::string SyntheticChain::action_name(Action action) const {
  if (action < 0 || action >= spec_.num_actions) throw ActionOutOfRange("synthetic chain: no action " + std::to_string(action));
  return "a" + std::to_string(action);
}

Observation SyntheticChain::reset() {
  position_ = 0;
  doomed_at_ = 0;
  return {position_};
}

Observation SyntheticChain::apply(Action action) {
  if (position_ == kOffChain) return {kOffChain};
  const std::size_t t = static_cast<std::size_t>(position_);
  if (t >= correct_.size() || (doomed_at_ != 0 && t == doomed_at_)) {
    position_ = kOffChain;
  } else if (action == correct_[t]) {
    ++position_;
  } else if (action == decoy_[t] && doomed_at_ == 0) {
    // Looks like progress, but the run can no longer finish.
    doomed_at_ = t + spec_.alias_depth;
    ++position_;
  } else {
    position_ = kOffChain;
  }
  return {position_};
}

std::string SyntheticChain::render() const {
  if (position_ == kOffChain) return "off the chain\n";
  return "step " + std::to_string(position_) + " of " + std::to_string(correct_.size()) +
         (doomed_at_ ? " (doomed: fails at step " + std::to_string(doomed_at_) + ")" : "") + "\n";
}

Demonstration SyntheticChain::record(const std::string& environment_name) {
  return record_demonstration(environment_name, *this, correct_, structure_);
}

namespace registrars {

namespace {
void add_chain(Registry& registry, const std::string& name, const std::string& description, ChainSpec spec) {
  registry.add(EnvironmentEntry{
      name, description, [spec] { return std::make_unique<SyntheticChain>(spec); }, name + ".json",
      [spec, name] { return SyntheticChain(spec).record(name); }});
}
}  // namespace

void register_synthetic_chains(Registry& registry) {
  add_chain(registry, "chain", "synthetic Markov chain, k = 5 actions, H = 60, one advancing action per step",
            ChainSpec{});
  ChainSpec aliased;
  aliased.alias_every = 10;
  aliased.alias_depth = 3;
  add_chain(registry, "chain-aliased",
            "synthetic chain, k = 5, H = 60, every 10th step aliased (a decoy dooms the run 3 steps later)", aliased);
  ChainSpec sketched;
  sketched.sketch = {"b1", "b2", "b1", "b3", "b1", "b2", "b1", "b3", "b1", "b2"};
  add_chain(registry, "chain-sketch", "synthetic chain generated from a sketch of 10 elements over 3 repeating subtasks",
            sketched);
  // Issue 16's shapes: three distinct subtasks between two instances of the
  // first one, so their first instances lie in a gap of every hypothesis
  // that assigns it; and the same after a unique element of unknown length.
  ChainSpec gapped;
  gapped.sketch = {"b1", "b2", "b3", "b4", "b1", "b2", "b3", "b4", "b1", "b2", "b3", "b4"};
  add_chain(registry, "chain-sketch-gap",
            "synthetic chain from the sketch (b1 b2 b3 b4) x 3: three subtasks between repeats of the first", gapped);
  ChainSpec unique = gapped;
  unique.sketch.insert(unique.sketch.begin(), "b0");
  add_chain(registry, "chain-sketch-unique",
            "synthetic chain from the sketch b0 (b1 b2 b3 b4) x 3: a unique subtask before the first repeat", unique);
}

}  // namespace registrars
}  // namespace plots
