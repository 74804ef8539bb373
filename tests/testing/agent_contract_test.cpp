// The agent contract of plots::testing: every registered agent meets it, and
// each check fails, by name, on an agent built to break it (so no check
// passes whatever the agent does).
#include <catch2/catch.hpp>

#include <algorithm>

#include "plots/domains/synthetic_chain.h"
#include "support/test_support.h"

using namespace plots;

namespace {

// A sketched, aliased chain, so that every agent (sketch and oracle need a
// sketch and an alignment) runs, and backtracking happens.
ChainSpec sketched_aliased_chain() {
  ChainSpec spec;
  spec.sketch = {"b1", "b2", "b1", "b3", "b1"};
  spec.alias_every = 4;
  spec.seed = 5;
  return spec;
}

const ConformanceCheck& named(const ConformanceReport& report, const std::string& name) {
  const auto found = std::find_if(report.checks.begin(), report.checks.end(),
                                  [&](const ConformanceCheck& c) { return c.name == name; });
  REQUIRE(found != report.checks.end());
  return *found;
}

// Only the named check fails; every other passes.
void check_fails_only(const ConformanceReport& report, const std::string& name) {
  INFO(report.text());
  for (const ConformanceCheck& check : report.checks) CHECK(check.passed == (check.name != name));
}

// BPS with one flaw switched on.
struct Flaw {
  bool varies_between_instances = false;  // a counter shared by every instance
  bool reads_demonstration = false;       // its first action depends on the demonstration
  bool ignores_missing_sketch = false;    // (with needs.sketch) runs without one
  bool gives_up = false;                  // reports "no plan" after one episode
};

class FlawedAgent final : public Agent {
 public:
  FlawedAgent(Flaw flaw, std::shared_ptr<int> instances) : flaw_(flaw), instances_(std::move(instances)) {
    ++*instances_;
  }
  void start(const Task& task) override {
    bps_.start(task);
    num_actions_ = task.num_actions;
    shift_ = 0;
    if (flaw_.reads_demonstration && !task.demonstration.empty()) shift_ = 1;
    if (flaw_.varies_between_instances && *instances_ % 2 == 0) shift_ = 1;
  }
  bool begin_episode() override {
    ++episode_;
    if (flaw_.gives_up && episode_ > 1) return false;
    return bps_.begin_episode();
  }
  Action propose(std::size_t step, const Observation& observation, Rng& rng) override {
    Action action = bps_.propose(step, observation, rng);
    // BPS over actions renamed by one: another search order, so another run.
    return static_cast<Action>((action + shift_) % num_actions_);
  }
  void observe(std::size_t step, Action action, const Observation& next, bool matched) override {
    bps_.observe(step, static_cast<Action>((action + num_actions_ - shift_) % num_actions_), next, matched);
  }
  std::size_t repeated_steps() override { return bps_.repeated_steps(); }
  AgentStats stats() const override { return bps_.stats(); }

 private:
  PlanSearchAgent bps_;
  Flaw flaw_;
  std::shared_ptr<int> instances_;
  int num_actions_ = 1;
  int shift_ = 0;
  std::uint64_t episode_ = 0;
};

// Tries action (episode + step) mod k at each step, so an episode never
// takes the previous one's actions, yet claims to repeat every step the
// previous episode matched.
class ClaimsRepeats final : public Agent {
 public:
  void start(const Task& task) override { num_actions_ = task.num_actions; }
  bool begin_episode() override {
    ++episode_;
    return true;
  }
  Action propose(std::size_t step, const Observation&, Rng&) override {
    return static_cast<Action>((episode_ + step) % static_cast<std::uint64_t>(num_actions_));
  }
  void observe(std::size_t step, Action, const Observation&, bool matched) override {
    if (matched) matched_ = step + 1;
  }
  std::size_t repeated_steps() override {
    const std::size_t claimed = matched_;
    matched_ = 0;
    return claimed;
  }

 private:
  int num_actions_ = 1;
  std::uint64_t episode_ = 0;
  std::size_t matched_ = 0;
};

ConformanceReport check_made(const testing::AgentMaker& make_agent, const AgentNeeds& needs = {}) {
  ChainSpec spec;
  spec.horizon = 6;
  spec.num_actions = 4;
  spec.sketch = {"a", "b", "a"};
  spec.seed = 3;
  const Demonstration demo = SyntheticChain(spec).record("chain-test");
  const EnvironmentFactory make = [spec] { return std::make_unique<SyntheticChain>(spec); };
  testing::AgentContractOptions options;
  options.seed = 4;
  options.max_episodes = 300;
  return testing::check_agent(make_agent, make, demo, needs, options);
}

ConformanceReport check_flawed(const Flaw& flaw, const AgentNeeds& needs = {}) {
  auto instances = std::make_shared<int>(0);
  return check_made([flaw, instances] { return std::make_unique<FlawedAgent>(flaw, instances); }, needs);
}

}  // namespace

TEST_CASE("plots::testing: every registered discrete agent meets the agent contract") {
  const ChainSpec spec = sketched_aliased_chain();
  const Demonstration demo = SyntheticChain(spec).record("chain-test");
  const EnvironmentFactory make = [spec] { return std::make_unique<SyntheticChain>(spec); };
  testing::AgentContractOptions options;
  options.seed = 9;
  options.max_episodes = 400;
  const Registry& registry = Registry::builtin();
  for (const std::string& name : registry.agent_names_of_kind(Registry::kDiscrete)) {
    INFO("agent " << name);
    const ConformanceReport report = testing::check_agent(registry.agent(name), make, demo, options);
    INFO(report.text());
    CHECK(report.passed());
    // The report lists every check of the one list, in its order.
    REQUIRE(report.checks.size() == testing::agent_contract_check_names().size());
    for (std::size_t i = 0; i < report.checks.size(); ++i) {
      CHECK(report.checks[i].name == testing::agent_contract_check_names()[i]);
    }
  }
}

TEST_CASE("plots::testing: each agent contract check fails, by name, on an agent that breaks it") {
  const std::vector<std::string>& names = testing::agent_contract_check_names();
  SECTION("an honest agent passes") {
    const ConformanceReport report = check_flawed(Flaw{});
    INFO(report.text());
    CHECK(report.passed());
  }
  SECTION("a run that depends on more than the seed") {
    Flaw flaw;
    flaw.varies_between_instances = true;
    const ConformanceReport report = check_flawed(flaw);
    // The second run (the determinism check's) is the one that differs,
    // and so, against the first, are the demonstration-use run and one of
    // the repeated-steps runs: the determinism check is the one that must
    // name it.
    INFO(report.text());
    CHECK_FALSE(named(report, names[0]).passed);
    CHECK_THAT(named(report, names[0]).problem, Catch::Contains("same seed"));
  }
  SECTION("repeated steps that the agent does not repeat") {
    const ConformanceReport report = check_made([] { return std::make_unique<ClaimsRepeats>(); });
    check_fails_only(report, names[1]);
    CHECK_THAT(named(report, names[1]).problem, Catch::Contains("asked at every step"));
  }
  SECTION("reading the demonstrated observations without needing them") {
    Flaw flaw;
    flaw.reads_demonstration = true;
    const ConformanceReport report = check_flawed(flaw);
    check_fails_only(report, names[2]);
    CHECK_THAT(named(report, names[2]).problem, Catch::Contains("reads them"));
  }
  SECTION("running on a demonstration without the sketch it declares it needs") {
    AgentNeeds needs;
    needs.sketch = true;
    const ConformanceReport report = check_flawed(Flaw{}, needs);  // BPS never asks for one
    check_fails_only(report, names[3]);
    CHECK_THAT(named(report, names[3]).problem, Catch::Contains("a sketch"));
  }
  SECTION("claiming that no plan exists for a recorded demonstration") {
    Flaw flaw;
    flaw.gives_up = true;
    const ConformanceReport report = check_flawed(flaw);
    CHECK_FALSE(named(report, names[4]).passed);
    CHECK_THAT(named(report, names[4]).problem, Catch::Contains("no plan"));
  }
}

TEST_CASE("plots::testing: learns_within holds every agent of a family to a budget, and names what fails") {
  SECTION("BPS's bound on a Markov chain: 1 + H(k-1) episodes at most") {
    testing::LearningTarget target;
    target.environment = "chain(horizon=12,actions=3)";
    target.families = {AgentFamily::plan_search};
    target.budget = 1 + 12 * 2;
    const std::vector<testing::LearningVerdict> verdicts = testing::learns_within(target);
    // bps, nosketch, auto: the chain has no sketch, so sketch and oracle
    // (which need one) are left out rather than failed.
    std::vector<std::string> agents;
    for (const auto& verdict : verdicts) {
      INFO(verdict.describe());
      CHECK(verdict.passed);
      if (std::find(agents.begin(), agents.end(), verdict.agent) == agents.end()) agents.push_back(verdict.agent);
    }
    CHECK(verdicts.size() == agents.size() * target.seeds.size());
    CHECK(std::find(agents.begin(), agents.end(), "bps") != agents.end());
    CHECK(std::find(agents.begin(), agents.end(), "sketch") == agents.end());
  }
  SECTION("a budget below what the procedure needs fails every run, saying so") {
    testing::LearningTarget target;
    target.environment = "chain(horizon=30,actions=5)";
    target.families = {AgentFamily::plan_search};
    target.except = {"auto", "nosketch"};
    // Learning needs at least one episode; with a budget of one, BPS learns
    // only if its first guess is right at each of 30 steps: chance 5^-30.
    target.budget = 1;
    const std::vector<testing::LearningVerdict> verdicts = testing::learns_within(target);
    REQUIRE(verdicts.size() == target.seeds.size());
    for (const auto& verdict : verdicts) {
      CHECK_FALSE(verdict.passed);
      CHECK_THAT(verdict.describe(), Catch::Contains("not learned within 1 episodes"));
    }
  }
  SECTION("a target that names an unknown agent, or matches none, is refused") {
    testing::LearningTarget target;
    target.environment = "chain";
    target.families = {AgentFamily::plan_search};
    target.except = {"no-such-agent"};
    CHECK_THROWS_AS(testing::learns_within(target), InputError);
    target.except.clear();
    target.families = {};
    CHECK_THROWS_AS(testing::learns_within(target), InputError);
  }
}
