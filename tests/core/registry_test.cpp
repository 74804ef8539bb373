// The registry: entries with metadata and parameters, choosing them by spec,
// names unique across kinds through sections, and copies that keep their
// sections.
#include <catch2/catch.hpp>

#include "plots/domains/synthetic_chain.h"
#include "support/test_support.h"

using namespace plots;
using Catch::Contains;

namespace {

// A section of another kind, as a module other than the core would add.
class WidgetSection final : public RegistrySection {
 public:
  std::string kind() const override { return "widget"; }
  std::unique_ptr<RegistrySection> clone() const override { return std::make_unique<WidgetSection>(*this); }
  void add_environment(const std::string& name) {
    registry().claim_environment_name(name, kind());
    names.push_back(name);
  }
  Registry* owner() const { return &registry(); }
  std::vector<std::string> names;
};

AgentEntry bps_named(const std::string& name) {
  return AgentEntry{name, "BPS", [](const Parameters&) { return std::make_unique<PlanSearchAgent>(); }, {}, {},
                    std::nullopt};
}

}  // namespace

TEST_CASE("Registry metadata replaces name tests: fixtures, Table 1 rows and columns, agent needs") {
  const Registry& registry = Registry::builtin();
  for (const char* chain : {"chain", "chain-aliased", "chain-sketch"}) {
    CHECK(registry.environment(chain).is_fixture);
    CHECK(!registry.environment(chain).table1);
  }
  // The paper's Table 1 lives with its domains: island and gem in their task
  // files, piano and CPR in their registrations.
  const std::map<std::string, int> rows = {{"island", 1}, {"gem", 2}, {"piano", 3}, {"cpr", 4}};
  for (const auto& [name, row] : rows) {
    INFO(name);
    const auto& table1 = registry.environment(name).table1;
    REQUIRE(table1);
    CHECK(table1->row == row);
    CHECK(table1->episodes.size() == 7);  // sketch, nosketch, bps, oracle, rmax, ucb, gail
    CHECK(!registry.environment(name).is_fixture);
  }
  CHECK(registry.environment("island").table1->episodes.at("sketch").episodes == 92);
  CHECK(registry.environment("gem").table1->episodes.at("gail").episodes == 9892);
  CHECK(registry.environment("cpr").table1->episodes.at("gail").episodes == 25653);
  CHECK(registry.environment("piano").table1->episodes.at("rmax").at_least);
  CHECK(!registry.environment("cpr").table1->episodes.at("rmax").at_least);

  CHECK(registry.agent("sketch").needs.sketch);
  CHECK(!registry.agent("sketch").needs.alignment);
  CHECK(registry.agent("oracle").needs.sketch);
  CHECK(registry.agent("oracle").needs.alignment);
  CHECK(!registry.agent("bps").needs.sketch);
  CHECK(registry.agent("bps").table1_column == 3);
  SketchAnnotation none;
  CHECK(registry.agent("oracle").needs.unmet(none, "demo.json") == std::optional<std::string>("demo.json has no sketch"));
  SketchAnnotation sketch_only;
  sketch_only.sketch = std::vector<std::string>{"a"};
  CHECK(registry.agent("oracle").needs.unmet(sketch_only, "demo.json") ==
        std::optional<std::string>("demo.json has no alignment"));
  CHECK(!registry.agent("sketch").needs.unmet(sketch_only, "demo.json"));
}

TEST_CASE("choose_environment: the committed demo by name, a recorded one for given parameters") {
  const Registry& registry = Registry::builtin();
  const EnvironmentChoice plain = registry.choose_environment("chain");
  CHECK(plain.spec() == "chain");
  CHECK(plain.demo_origin == DemoOrigin::committed);
  const Demonstration committed = plain.demo();
  CHECK(committed.horizon() == 60);
  CHECK_THAT(committed.source, Contains("chain.json"));

  const EnvironmentChoice long_chain = registry.choose_environment("chain(horizon=1000,actions=3,seed=9)");
  CHECK(long_chain.spec() == "chain(actions=3,horizon=1000,seed=9)");
  CHECK(long_chain.demo_origin == DemoOrigin::recorded);
  const Demonstration recorded = long_chain.demo();
  CHECK(recorded.horizon() == 1000);
  CHECK(recorded.environment == "chain");
  CHECK(recorded.source == "<recorded chain(actions=3,horizon=1000,seed=9) expert>");
  auto environment = long_chain.make();
  CHECK(environment->num_actions() == 3);
  // It is the chain those parameters describe, and BPS learns it.
  ChainSpec spec;
  spec.horizon = 1000;
  spec.num_actions = 3;
  spec.seed = 9;
  CHECK(recorded.observations == SyntheticChain(spec).record("chain").observations);
  const LearnResult result = testing::learn_with(long_chain.make, recorded, "bps", 1);
  CHECK(result.learned());
  CHECK(result.plan == SyntheticChain(spec).expert_plan());

  // The defaults of each chain are its own: chain-aliased stays aliased.
  const Demonstration aliased = registry.choose_environment("chain-aliased(horizon=200)").demo();
  CHECK(aliased.horizon() == 200);
  ChainSpec aliased_spec;
  aliased_spec.horizon = 200;
  aliased_spec.alias_every = 10;
  aliased_spec.alias_depth = 3;
  CHECK(aliased.observations == SyntheticChain(aliased_spec).record("chain-aliased").observations);

  // A sketch given as a parameter builds its subtasks and annotates the demo.
  const Demonstration sketched = registry.choose_environment("chain(sketch=a.b.a.b.c)").demo();
  REQUIRE(sketched.sketch());
  CHECK(*sketched.sketch() == std::vector<std::string>{"a", "b", "a", "b", "c"});
  CHECK(sketched.alignment());
}

TEST_CASE("choose_environment refuses bad parameters, naming them") {
  const Registry& registry = Registry::builtin();
  CHECK_THROWS_WITH(registry.choose_environment("chain(horizn=5)"),
                    Contains("environment 'chain' has no parameter 'horizn'") && Contains("horizon (uint, default 60)"));
  CHECK_THROWS_WITH(registry.choose_environment("chain(actions=1)"),
                    Contains("environment 'chain(actions=1)'") && Contains("needs at least 2 actions"));
  CHECK_THROWS_WITH(registry.choose_environment("chain(horizon=0)"), Contains("horizon must be positive"));
  CHECK_THROWS_WITH(registry.choose_environment("chain(horizon=1000000000000)"), Contains("is more than"));
  CHECK_THROWS_WITH(registry.choose_environment("chain(horizon=10,sketch=a.b)"),
                    Contains("parameter 'horizon' has no effect here: with a sketch ('a.b')"));
  CHECK_THROWS_WITH(registry.choose_environment("chain(sketch=a..b)"), Contains("empty label"));
  CHECK_THROWS_WITH(registry.choose_environment("island(horizon=5)"), Contains("environment 'island' takes no parameters"));
  CHECK_THROWS_WITH(registry.choose_environment("nowhere"), Contains("unknown environment 'nowhere'") && Contains("chain"));
  CHECK_THROWS_AS(registry.choose_environment("chain(horizon=5"), InputError);
}

TEST_CASE("choose_agent: parameters from the spec or from a flag, refused where the agent has none") {
  const Registry& registry = Registry::builtin();
  const AgentChoice sketch = registry.choose_agent("sketch(hypotheses=3)");
  CHECK(sketch.name == "sketch");
  CHECK(sketch.parameters.unsigned_integer("hypotheses") == 3);
  CHECK(sketch.spec() == "sketch(hypotheses=3)");
  CHECK(sketch.needs.sketch);
  CHECK(registry.choose_agent("sketch").parameters.unsigned_integer("hypotheses") == 8);
  CHECK(registry.choose_agent("sketch", {{"hypotheses", "5"}}).parameters.unsigned_integer("hypotheses") == 5);
  CHECK_THROWS_WITH(registry.choose_agent("sketch(hypotheses=3)", {{"hypotheses", "5"}}), Contains("given twice"));
  CHECK_THROWS_WITH(registry.choose_agent("bps", {{"hypotheses", "5"}}),
                    Contains("agent 'bps' has no parameter 'hypotheses'; valid parameters: none"));
  CHECK_THROWS_WITH(registry.choose_agent("sketch(hypotheses=0)").make(), Contains("must be at least 1"));

  // The parameter reaches the agent: with the same seed, N1 = 1 and N1 = 8
  // track different hypotheses, while N1 = 8 given or defaulted are one run.
  const Demonstration demo = registry.default_demo("island");
  auto stats = [&](const std::string& spec) {
    return testing::learn_with(registry.environment("island").make, demo, spec, 1).agent_stats;
  };
  CHECK(stats("sketch(hypotheses=1)") != stats("sketch"));
  CHECK(stats("sketch(hypotheses=8)") == stats("sketch"));
}

TEST_CASE("Names are unique across kinds, sections claim theirs through the registry") {
  Registry registry = Registry::builtin();
  auto section = std::make_unique<WidgetSection>();
  WidgetSection& widgets = dynamic_cast<WidgetSection&>(registry.add_section(std::move(section)));
  widgets.add_environment("gadget");
  CHECK(registry.environment_kind("gadget") == std::optional<std::string>("widget"));
  CHECK(registry.environment_kind("chain") == std::optional<std::string>(Registry::kDiscrete));
  CHECK(!registry.environment_kind("nowhere"));
  CHECK(registry.environment_names_of_kind("widget") == std::vector<std::string>{"gadget"});
  CHECK_THAT(registry.list_environments(), Contains("registered environments: chain") &&
                                               Contains("; widget environments: gadget"));

  CHECK_THROWS_WITH(widgets.add_environment("chain"), Contains("'chain' is already registered as a discrete environment"));
  EnvironmentEntry clash;
  clash.name = "gadget";
  clash.make = [] { return std::make_unique<SyntheticChain>(ChainSpec{}); };
  CHECK_THROWS_WITH(registry.add(clash), Contains("'gadget' is already registered as a widget environment"));
  CHECK_THROWS_WITH(registry.environment("gadget"), Contains("'gadget' is a widget environment, not a discrete one"));
  CHECK_THROWS_WITH(registry.add(bps_named("bps")), Contains("discrete agent 'bps' is registered twice"));
  CHECK_THROWS_AS(registry.add_section(std::make_unique<WidgetSection>()), Error);

  // A copy has its own sections, owned by the copy.
  Registry copy = registry;
  auto* copied = dynamic_cast<WidgetSection*>(copy.section("widget"));
  REQUIRE(copied);
  CHECK(copied != &widgets);
  CHECK(copied->owner() == &copy);
  copied->add_environment("gizmo");
  CHECK(copy.environment_kind("gizmo"));
  CHECK(!registry.environment_kind("gizmo"));
  // ... and a moved one takes them along.
  Registry moved = std::move(copy);
  CHECK(dynamic_cast<WidgetSection*>(moved.section("widget"))->owner() == &moved);
}

TEST_CASE("An entry with parameters must say how to configure them") {
  Registry registry;
  EnvironmentEntry entry;
  entry.name = "configurable";
  entry.parameters = {unsigned_parameter("size", 3, "")};
  CHECK_THROWS_WITH(registry.add(entry), Contains("has parameters but no configure"));
  entry.configure = [](const Parameters& parameters) {
    ChainSpec spec;
    spec.horizon = parameters.unsigned_integer("size");
    ConfiguredEnvironment configured;
    configured.make = [spec] { return std::make_unique<SyntheticChain>(spec); };
    configured.record_demo = [spec] { return SyntheticChain(spec).record("configurable"); };
    return configured;
  };
  registry.add(entry);
  // make and record_demo come from the defaults; with no committed demo the
  // recorded one is the default demonstration.
  const EnvironmentEntry& added = registry.environment("configurable");
  REQUIRE(added.make);
  CHECK(added.record_demo().horizon() == 3);
  const EnvironmentChoice choice = registry.choose_environment("configurable");
  CHECK(choice.demo_origin == DemoOrigin::recorded);
  CHECK(choice.demo().horizon() == 3);
  CHECK(registry.choose_environment("configurable(size=7)").demo().horizon() == 7);
}

TEST_CASE("a chain parameter that would have no effect is refused, naming it") {
  const Registry& registry = Registry::builtin();
  // chain-sketch's sketch fixes its length: a horizon would be ignored.
  CHECK_THROWS_WITH(registry.choose_environment("chain-sketch(horizon=10000)"),
                    Contains("environment 'chain-sketch(horizon=10000)': parameter 'horizon' has no effect here"));
  CHECK_THROWS_WITH(registry.choose_environment("chain(max_subtask_length=9)"),
                    Contains("parameter 'max_subtask_length' has no effect here: without a sketch"));
  CHECK_THROWS_WITH(registry.choose_environment("chain(alias_depth=5)"),
                    Contains("parameter 'alias_depth' has no effect here: without decoys"));
  // Each has its effect where it applies.
  CHECK(registry.choose_environment("chain-sketch(sketch=,horizon=7)").demo().horizon() == 7);
  CHECK(registry.choose_environment("chain(alias_every=4,alias_depth=2)").demo().horizon() == 60);
  const Demonstration sketched = registry.choose_environment("chain(sketch=a.b,min_subtask_length=3,max_subtask_length=3)").demo();
  CHECK(sketched.horizon() == 6);
}

TEST_CASE("a chain too large for the machine is refused before it is built") {
  const Registry& registry = Registry::builtin();
  CHECK_THROWS_WITH(registry.choose_environment("chain(actions=100000000)"), Contains("is more than 1000000"));
  // A lower bound of what it allocates, set against what the process can hold.
  const std::uint64_t can_hold = memory_the_process_can_hold();
  REQUIRE(can_hold > 0);
  CHECK_THROWS_WITH(check_fits_in_memory(static_cast<long double>(can_hold) + 1, "a chain"),
                    Contains("a chain needs at least") && Contains("more than the"));
  CHECK_NOTHROW(check_fits_in_memory(1 << 20, "a chain"));
}

TEST_CASE("an agent entry's make({}) means every parameter at its default") {
  const AgentEntry& sketch = Registry::builtin().agent("sketch");
  REQUIRE(!sketch.parameters.empty());
  auto agent = sketch.make({});
  CHECK(agent != nullptr);
  CHECK(sketch.make_default() != nullptr);
  // An environment entry's configure likewise.
  const EnvironmentEntry& chain = Registry::builtin().environment("chain");
  CHECK(chain.configure({}).make()->num_actions() == 5);
}

TEST_CASE("an environment factory that returns a null pointer or throws a non-standard exception is named") {
  Registry registry;
  EnvironmentEntry null_entry;
  null_entry.name = "nothing";
  null_entry.make = []() -> std::unique_ptr<Environment> { return nullptr; };
  registry.add(null_entry);
  CHECK_THROWS_AS(registry.environment("nothing").make(), EnvironmentContractError);
  CHECK_THROWS_WITH(registry.choose_environment("nothing").make(),
                    "environment 'nothing': the factory returned no environment (a null pointer)");
  EnvironmentEntry throwing;
  throwing.name = "throws";
  throwing.make = []() -> std::unique_ptr<Environment> { throw 7; };
  registry.add(throwing);
  CHECK_THROWS_WITH(registry.environment("throws").make(),
                    "environment 'throws': the factory threw an exception that is not a std::exception");
  // A std::exception passes as it is: its own message says more.
  EnvironmentEntry refusing;
  refusing.name = "refuses";
  refusing.make = []() -> std::unique_ptr<Environment> { throw InputError("tea.json: missing"); };
  registry.add(refusing);
  CHECK_THROWS_AS(registry.environment("refuses").make(), InputError);
}

TEST_CASE("Agents declare what they read of the demo, the registry refuses a level below their needs") {
  const Registry& registry = Registry::builtin();
  CHECK(registry.agent("bps").reads == DemonstrationUse::observations);
  CHECK(registry.agent("nosketch").reads == DemonstrationUse::observations);
  CHECK(registry.agent("gail").reads == DemonstrationUse::observations);
  CHECK(registry.agent("sketch").reads == DemonstrationUse::sketch);
  CHECK(registry.agent("sketch-paper").reads == DemonstrationUse::sketch);
  CHECK(registry.agent("modular").reads == DemonstrationUse::sketch);
  CHECK(registry.agent("oracle").reads == DemonstrationUse::alignment);
  // auto needs nothing but reads the alignment when there is one; its
  // sources choose the level.
  CHECK(!registry.agent("auto").needs.alignment);
  CHECK(registry.choose_agent("auto").reads == DemonstrationUse::alignment);
  CHECK(registry.choose_agent("auto(sources=sketch.repeats.memory)").reads == DemonstrationUse::sketch);
  CHECK(registry.choose_agent("auto(sources=repeats.memory)").reads == DemonstrationUse::observations);
  // The paper's PLOTS-Sketch column is shown for the algorithm as published
  // and for the agent that extends it.
  CHECK(registry.choose_agent("sketch-paper").paper_column == "sketch");
  CHECK(registry.choose_agent("sketch").paper_column == "sketch");
  CHECK(registry.choose_agent("bps").paper_column == "bps");

  Registry mine;
  AgentEntry entry = registry.agent("oracle");
  entry.name = "under-declared";
  entry.reads = DemonstrationUse::sketch;  // but it needs the alignment
  CHECK_THROWS_WITH(mine.add(entry), Catch::Contains("needs the demo's alignment") && Catch::Contains("+ sketch"));
}

TEST_CASE("The default agent is the paper's PLOTS agent for what the demonstration carries, and is registered") {
  const Registry& registry = Registry::builtin();
  Demonstration plain = registry.default_demo("chain");
  REQUIRE_FALSE(plain.sketch());
  CHECK(default_agent_for(plain) == "nosketch");

  Demonstration sketched = registry.default_demo("island");
  REQUIRE(sketched.sketch());
  CHECK(default_agent_for(sketched) == "sketch");
  // The alignment is the oracle's information: the default does not switch to
  // an agent that reads it.
  sketched.structure.alignment.reset();
  CHECK(default_agent_for(sketched) == "sketch");

  for (const Demonstration* demo : {&plain, &sketched}) {
    const AgentChoice agent = registry.choose_agent(default_agent_for(*demo), {});
    CHECK_FALSE(agent.needs.alignment);
  }
}
