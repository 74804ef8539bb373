#include "plots/domains/synthetic_chain.h"

#include <limits>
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

void SyntheticChain::apply_into(Action action, Observation& next) {
  next.resize(1);
  if (position_ == kOffChain) {
    next[0] = kOffChain;
    return;
  }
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
  next[0] = position_;
}

void SyntheticChain::save_state(std::vector<std::int64_t>& words) const {
  words.push_back(position_);
  words.push_back(static_cast<std::int64_t>(doomed_at_));
}

void SyntheticChain::restore_state(const std::int64_t* words, std::size_t count) {
  if (count != 2) throw Error("synthetic chain: a snapshot has 2 words, got " + std::to_string(count));
  position_ = static_cast<std::int32_t>(words[0]);
  doomed_at_ = static_cast<std::size_t>(words[1]);
}

std::string SyntheticChain::render() const {
  if (position_ == kOffChain) return "off the chain\n";
  return "step " + std::to_string(position_) + " of " + std::to_string(correct_.size()) +
         (doomed_at_ ? " (doomed: fails at step " + std::to_string(doomed_at_) + ")" : "") + "\n";
}

Demonstration SyntheticChain::record(const std::string& environment_name) {
  return record_demonstration(environment_name, *this, correct_, structure_);
}

namespace {

// A procedure longer than this would take gigabytes before the first episode.
constexpr std::uint64_t kLongestChain = 100000000;
// More actions than this and a chain is no longer a test of learning: a
// learner tries a step's actions one an episode, so a single step would
// outlast plots-run's default budget of 10^5 episodes tenfold, and every run
// holds every action's name.
constexpr std::uint64_t kMostActions = 1000000;
// The least a chain of H steps and k actions allocates, per step and per
// action: the demonstration's observation (a vector and its one value), the
// correct and decoy actions; the task's name of each action. A lower bound:
// the real figure is several times larger.
constexpr std::uint64_t kLeastBytesPerStep = sizeof(Observation) + sizeof(std::int32_t) + 2 * sizeof(Action);
constexpr std::uint64_t kLeastBytesPerAction = sizeof(std::string);

// The parameters every chain takes, with `defaults` (one registered chain's
// spec) as their defaults. A sketch is written with '.' between labels.
ParameterSpecs chain_parameters(const ChainSpec& defaults) {
  std::string sketch;
  for (const std::string& label : defaults.sketch) sketch += (sketch.empty() ? "" : ".") + label;
  return {
      unsigned_parameter("horizon", defaults.horizon, "actions in the procedure (without a sketch)"),
      unsigned_parameter("actions", static_cast<std::uint64_t>(defaults.num_actions),
                         "number of actions k (at most " + std::to_string(kMostActions) + ")"),
      unsigned_parameter("seed", defaults.seed, "draws the correct actions, subtasks and decoys"),
      unsigned_parameter("alias_every", defaults.alias_every, "every n-th step has a decoy (0 = none)"),
      unsigned_parameter("alias_depth", defaults.alias_depth, "a decoy dooms the run this many steps later"),
      string_parameter("sketch", sketch, "subtask labels separated by '.', e.g. a.b.a (empty = none)"),
      unsigned_parameter("min_subtask_length", defaults.min_subtask_length, "shortest subtask (with a sketch)"),
      unsigned_parameter("max_subtask_length", defaults.max_subtask_length, "longest subtask (with a sketch)"),
  };
}

// Refuses a parameter the user gave that this combination ignores: a value
// that changes nothing is a mistake the user should hear about.
void refuse_without_effect(const Parameters& parameters, const std::string& name, bool has_effect,
                           const std::string& owner, const std::string& why) {
  if (parameters.given(name) && !has_effect) {
    throw InputError(owner + ": parameter '" + name + "' has no effect here: " + why);
  }
}

ChainSpec chain_spec(const Parameters& parameters, const std::string& owner) {
  ChainSpec spec;
  const std::uint64_t actions = parameters.unsigned_integer("actions");
  if (actions > kMostActions) {
    throw InputError(owner + ": actions = " + std::to_string(actions) + " is more than " + std::to_string(kMostActions));
  }
  spec.num_actions = static_cast<int>(actions);
  spec.horizon = parameters.unsigned_integer("horizon");
  if (spec.horizon > kLongestChain) {
    throw InputError(owner + ": horizon = " + std::to_string(spec.horizon) + " is more than " +
                     std::to_string(kLongestChain));
  }
  spec.seed = parameters.unsigned_integer("seed");
  spec.alias_every = parameters.unsigned_integer("alias_every");
  spec.alias_depth = parameters.unsigned_integer("alias_depth");
  spec.min_subtask_length = parameters.unsigned_integer("min_subtask_length");
  spec.max_subtask_length = parameters.unsigned_integer("max_subtask_length");
  const std::string& sketch = parameters.string("sketch");
  const bool sketched = !sketch.empty();
  refuse_without_effect(parameters, "horizon", !sketched, owner,
                        "with a sketch ('" + sketch + "') the subtasks decide the length; give sketch= (empty) to set a "
                        "horizon instead");
  for (const char* length : {"min_subtask_length", "max_subtask_length"}) {
    refuse_without_effect(parameters, length, sketched, owner, "without a sketch there are no subtasks");
  }
  refuse_without_effect(parameters, "alias_depth", spec.alias_every > 0, owner,
                        "without decoys (alias_every = 0) nothing is doomed");
  std::uint64_t longest = spec.horizon;
  if (sketched) {
    std::size_t start = 0;
    while (true) {
      const std::size_t dot = sketch.find('.', start);
      const std::string label = sketch.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
      if (label.empty()) throw InputError(owner + ": sketch '" + sketch + "' has an empty label");
      spec.sketch.push_back(label);
      if (dot == std::string::npos) break;
      start = dot + 1;
    }
    if (spec.max_subtask_length > kLongestChain / spec.sketch.size()) {
      throw InputError(owner + ": max_subtask_length = " + std::to_string(spec.max_subtask_length) + " is too long");
    }
    longest = spec.max_subtask_length * spec.sketch.size();
  }
  check_fits_in_memory(static_cast<long double>(longest) * kLeastBytesPerStep +
                           static_cast<long double>(actions) * kLeastBytesPerAction,
                       owner + ": a chain of up to " + std::to_string(longest) + " steps and " + std::to_string(actions) +
                           " actions");
  return spec;
}

void add_chain(Registry& registry, const std::string& name, const std::string& description, const ChainSpec& defaults) {
  EnvironmentEntry entry;
  entry.name = name;
  entry.description = description;
  entry.demo_file = name + ".json";
  entry.is_fixture = true;
  entry.parameters = chain_parameters(defaults);
  entry.configure = [name](const Parameters& parameters) {
    const std::string label = parameters.spec(name);
    const ChainSpec spec = chain_spec(parameters, "environment '" + label + "'");
    try {
      SyntheticChain probe(spec);  // refuses a bad combination now, not at the first episode
    } catch (const InputError& e) {
      throw InputError("environment '" + label + "': " + e.what());
    }
    ConfiguredEnvironment configured;
    configured.make = [spec] { return std::make_unique<SyntheticChain>(spec); };
    configured.record_demo = [spec, name, label] {
      Demonstration demo = SyntheticChain(spec).record(name);
      demo.source = "<recorded " + label + " expert>";
      return demo;
    };
    return configured;
  };
  registry.add(std::move(entry));
}

}  // namespace

namespace registrars {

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
  // Gapped shapes: three distinct subtasks between two instances of the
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
