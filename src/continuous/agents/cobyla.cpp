#include "plots/continuous/agents/cobyla.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>

#include <nlopt.hpp>

#include "plots/continuous/registry.h"

namespace plots {

CobylaAgent::CobylaAgent(CobylaOptions options) : options_(options) {
  if (options_.evaluations_per_step < 1) throw InputError("cobyla: evaluations_per_step must be at least 1");
  for (double fraction : {options_.random_start_step, options_.seeded_start_step}) {
    if (!(fraction > 0.0 && fraction <= 1.0)) throw InputError("cobyla: initial step fractions must lie in (0, 1]");
  }
}

void CobylaAgent::start(const ContinuousTask& task) {
  task_ = task;
  stats_ = {{"searches", 0},      {"seeded_starts", 0}, {"continued_starts", 0}, {"random_starts", 0},
            {"seeded_first_try", 0}, {"backtracks", 0}, {"gave_up", 0},         {"evaluations", 0}};
  sketch_element_of_step_.clear();
  if (!options_.seed_from_sketch) return;
  if (!task.structure.sketch) {
    throw InputError(task.demo_source + " has no sketch; cobyla-sketch needs a sketch with an alignment (use cobyla)");
  }
  if (!task.structure.alignment) {
    throw InputError(task.demo_source + " has a sketch but no alignment; cobyla-sketch needs both (use cobyla)");
  }
  const std::vector<std::size_t>& alignment = *task.structure.alignment;
  sketch_element_of_step_.assign(task.horizon, 0);
  for (std::size_t j = 0; j < alignment.size(); ++j) {
    const std::size_t end = j + 1 < alignment.size() ? alignment[j + 1] : task.horizon;
    for (std::size_t t = alignment[j]; t < end; ++t) sketch_element_of_step_[t] = j;
  }
}

std::optional<ContinuousAction> CobylaAgent::hypothesis_start(std::size_t step,
                                                                const std::vector<ContinuousAction>& plan) const {
  if (!options_.seed_from_sketch) return std::nullopt;
  const std::vector<std::string>& sketch = *task_.structure.sketch;
  const std::vector<std::size_t>& alignment = *task_.structure.alignment;
  const std::size_t element = sketch_element_of_step_[step];
  const std::size_t offset = step - alignment[element];
  // The latest earlier instance of the same subtask: its actions were
  // learned in the circumstances most like the present ones.
  for (std::size_t earlier = element; earlier-- > 0;) {
    if (sketch[earlier] != sketch[element]) continue;
    const std::size_t length = alignment[earlier + 1] - alignment[earlier];
    const std::size_t position = alignment[earlier] + offset;
    if (offset < length && position < plan.size()) return plan[position];
  }
  return std::nullopt;
}

std::optional<std::pair<ContinuousAction, Eigen::VectorXd>> CobylaAgent::continuation_start(
    std::size_t step, const std::vector<ContinuousAction>& plan) const {
  if (!options_.continue_motion || step == 0 || plan.size() < step) return std::nullopt;
  // With an alignment, a motion continues only within its subtask: where a
  // new subtask begins, the previous one's motion says nothing about it.
  auto same_subtask = [&](std::size_t earlier) {
    return sketch_element_of_step_.empty() || sketch_element_of_step_[earlier] == sketch_element_of_step_[step];
  };
  if (!same_subtask(step - 1)) return std::nullopt;
  const Eigen::VectorXd range = task_.bounds.upper - task_.bounds.lower;
  const ContinuousAction& last = plan[step - 1];
  if (step < 2 || !same_subtask(step - 2)) {
    // One action of the motion so far: hold it, with a random start's radius.
    return std::make_pair(last, Eigen::VectorXd(options_.random_start_step * range));
  }
  // Two: extrapolate the latest change linearly. The extrapolation misses by
  // about how much the change itself changes, which scales with the change,
  // so the trust region is half its largest component (as a fraction of the
  // range), kept between a hypothesis's radius and a random start's.
  const ContinuousAction change = last - plan[step - 2];
  const ContinuousAction start = (last + change).cwiseMax(task_.bounds.lower).cwiseMin(task_.bounds.upper);
  double largest = 0.0;
  for (Eigen::Index i = 0; i < range.size(); ++i) {
    if (range[i] > 0.0) largest = std::max(largest, std::abs(change[i]) / range[i]);
  }
  const double fraction = std::clamp(0.5 * largest, options_.seeded_start_step, options_.random_start_step);
  return std::make_pair(start, Eigen::VectorXd(fraction * range));
}

ContinuousAction CobylaAgent::random_start(Rng& rng) const {
  ContinuousAction action(task_.bounds.lower.size());
  for (Eigen::Index i = 0; i < action.size(); ++i) {
    action[i] = task_.bounds.lower[i] + uniform_unit(rng) * (task_.bounds.upper[i] - task_.bounds.lower[i]);
  }
  return action;
}

namespace {

struct StepSearch {
  // Inputs.
  EpisodeOracle* oracle = nullptr;
  const ActionBounds* bounds = nullptr;
  std::vector<ContinuousAction> actions;  // the learned prefix, then the candidate
  // Outcome.
  bool accepted = false;         // an episode matched this step within tolerance
  bool complete = false;         // ... and with it the whole demonstration
  bool out_of_episodes = false;  // the runner's budget is spent
  ContinuousAction accepted_action;
  long long evaluations = 0;
  std::exception_ptr error;      // an exception from the oracle, kept across NLopt
};

// The objective COBYLA minimises: the distance, at this step, between the
// observation the candidate reaches and the demonstrated one. One call is
// one episode. NLopt swallows exceptions thrown here (turning them into a
// bare "nlopt failure"), so errors are kept in the StepSearch and rethrown
// after optimize() returns; nlopt::forced_stop ends the search early.
double step_distance(const std::vector<double>& x, std::vector<double>& /*gradient: COBYLA uses none*/, void* data) {
  StepSearch& search = *static_cast<StepSearch*>(data);
  if (search.oracle->episodes_remaining() == 0) {
    search.out_of_episodes = true;
    throw nlopt::forced_stop();
  }
  ContinuousAction& candidate = search.actions.back();
  for (std::size_t i = 0; i < x.size(); ++i) {
    const Eigen::Index k = static_cast<Eigen::Index>(i);
    // COBYLA keeps to the bounds, but clamping guards against the last bit of
    // rounding in its trust-region arithmetic.
    candidate[k] = std::clamp(x[i], search.bounds->lower[k], search.bounds->upper[k]);
  }
  const std::size_t step = search.actions.size() - 1;
  EpisodeReport report;
  try {
    report = search.oracle->run_episode(search.actions);
  } catch (...) {
    search.error = std::current_exception();
    throw nlopt::forced_stop();
  }
  ++search.evaluations;
  if (report.matched < step) {
    search.error = std::make_exception_ptr(EnvironmentContractError(
        "cobyla: the learned prefix matched before but not now (step " + std::to_string(report.matched) +
        "); the environment is not deterministic"));
    throw nlopt::forced_stop();
  }
  if (report.matched > step) {
    search.accepted = true;
    search.complete = report.complete;
    search.accepted_action = candidate;
    throw nlopt::forced_stop();
  }
  return report.distances[step];
}

}  // namespace

void CobylaAgent::search(EpisodeOracle& oracle, Rng& rng) {
  const std::size_t horizon = task_.horizon;
  const std::size_t dimension = task_.action_dimension();
  std::vector<ContinuousAction> plan;
  // failed_starts[t]: searches at step t that failed since the agent last
  // arrived there. The first search may start from the hypothesis or the
  // continued motion; a retry starts at random.
  std::vector<std::size_t> failed_starts(horizon, 0);
  std::size_t backups = 0;

  while (plan.size() < horizon) {
    const std::size_t step = plan.size();
    if (oracle.episodes_remaining() == 0) return;

    const Eigen::VectorXd ranges = task_.bounds.upper - task_.bounds.lower;
    std::optional<ContinuousAction> start;
    Eigen::VectorXd radius;
    if (failed_starts[step] == 0) start = hypothesis_start(step, plan);
    const bool seeded = start.has_value();
    if (seeded) {
      radius = options_.seeded_start_step * ranges;
      ++stats_["seeded_starts"];
    } else if (auto continued = failed_starts[step] == 0 ? continuation_start(step, plan) : std::nullopt) {
      start = continued->first;
      radius = continued->second;
      ++stats_["continued_starts"];
    } else {
      start = random_start(rng);
      radius = options_.random_start_step * ranges;
      ++stats_["random_starts"];
    }
    ++stats_["searches"];

    StepSearch search;
    search.oracle = &oracle;
    search.bounds = &task_.bounds;
    search.actions = plan;
    search.actions.push_back(*start);

    nlopt::opt optimiser(nlopt::LN_COBYLA, static_cast<unsigned>(dimension));
    std::vector<double> lower(dimension), upper(dimension), initial_step(dimension), tiny(dimension), x(dimension);
    for (std::size_t i = 0; i < dimension; ++i) {
      const Eigen::Index k = static_cast<Eigen::Index>(i);
      lower[i] = task_.bounds.lower[k];
      upper[i] = task_.bounds.upper[k];
      const double range = upper[i] - lower[i];
      initial_step[i] = range > 0.0 ? radius[k] : 1.0;
      // Stop when the trust region has shrunk far below anything that moves
      // the observation: COBYLA has converged away from the demonstration.
      tiny[i] = range > 0.0 ? 1e-7 * range : 1e-12;
      x[i] = (*start)[k];
    }
    optimiser.set_lower_bounds(lower);
    optimiser.set_upper_bounds(upper);
    optimiser.set_initial_step(initial_step);
    optimiser.set_xtol_abs(tiny);
    const std::uint64_t budget = std::min<std::uint64_t>(options_.evaluations_per_step, oracle.episodes_remaining());
    optimiser.set_maxeval(static_cast<int>(budget));
    optimiser.set_min_objective(step_distance, &search);
    double distance = std::numeric_limits<double>::infinity();
    try {
      optimiser.optimize(x, distance);
    } catch (const nlopt::forced_stop&) {
      // accepted, out of episodes, or an error kept in `search`
    } catch (const nlopt::roundoff_limited&) {
      // COBYLA cannot make progress: a failed search like any other
    } catch (const std::exception& e) {
      if (!search.error) throw Error(std::string("cobyla: NLopt failed: ") + e.what());
    }
    if (search.error) std::rethrow_exception(search.error);
    stats_["evaluations"] += search.evaluations;

    if (search.accepted) {
      if (seeded && search.evaluations == 1) ++stats_["seeded_first_try"];
      if (search.complete) return;
      plan.push_back(search.accepted_action);
      if (step + 1 < horizon) failed_starts[step + 1] = 0;
      continue;
    }
    if (search.out_of_episodes || oracle.episodes_remaining() == 0) return;

    // This step cannot be matched from here within the budget. The previous
    // step may have left the arm in a posture from which it is out of reach,
    // so re-solve that step from another start — a bounded number of times.
    ++failed_starts[step];
    if (backups == options_.max_backups) {
      stats_["gave_up"] = 1;
      return;
    }
    ++backups;
    ++stats_["backtracks"];
    if (step > 0) {
      plan.pop_back();
      ++failed_starts[step - 1];
      failed_starts[step] = 0;
    }
  }
}

AgentStats CobylaAgent::stats() const { return stats_; }

ParameterSpecs cobyla_parameters(bool seed_from_sketch) {
  const CobylaOptions defaults;
  return {unsigned_parameter("evaluations_per_step", defaults.evaluations_per_step,
                             "episodes one step's search may spend before it fails"),
          unsigned_parameter("max_backups", defaults.max_backups, "back-ups allowed before the agent gives up"),
          boolean_parameter("continue_motion", seed_from_sketch,
                            "where no earlier instance offers an action, start from the plan's latest motion "
                            "extrapolated (within the subtask, given an alignment)")};
}

std::unique_ptr<ContinuousAgent> make_cobyla_agent(bool seed_from_sketch, const Parameters& parameters) {
  CobylaOptions options;
  options.seed_from_sketch = seed_from_sketch;
  options.evaluations_per_step = static_cast<std::size_t>(parameters.unsigned_integer("evaluations_per_step"));
  options.max_backups = static_cast<std::size_t>(parameters.unsigned_integer("max_backups"));
  options.continue_motion = parameters.boolean("continue_motion");
  return std::make_unique<CobylaAgent>(options);
}

namespace registrars {

void register_cobyla_agents(Registry& registry) {
  ContinuousSection& section = continuous_section(registry);
  section.add(ContinuousAgentEntry{
      "cobyla", "COBYLA action search per step from random starts, with bounded back-ups",
      [](const Parameters& parameters) { return make_cobyla_agent(false, parameters); }, cobyla_parameters(false), {},
      std::nullopt});
  ContinuousAgentEntry seeded{
      "cobyla-sketch",
      "COBYLA seeded with the action learned at the same offset of an earlier instance of the subtask, else with "
      "the subtask's motion so far extrapolated (needs sketch + alignment)",
      [](const Parameters& parameters) { return make_cobyla_agent(true, parameters); }, cobyla_parameters(true),
      AgentNeeds{/*sketch=*/true, /*alignment=*/true}, std::nullopt};
  // It reads the alignment it needs: listings and plots-bench's table say so,
  // and never compare it with cobyla as if both read the same.
  seeded.reads = DemonstrationUse::alignment;
  section.add(std::move(seeded));
}

}  // namespace registrars
}  // namespace plots
