// The Craft rules, one at a time, in worlds built for each: movement and
// facing, `use` on every kind of target, crafting, and the observation.
#include <catch2/catch.hpp>

#include "craft_test_support.h"

using namespace plots;
using namespace plots::testing;

namespace {

// Agent at (3, 3); around it: wood above (3, 2), stone left (2, 3), water
// right (4, 3), empty below (3, 4).
const std::vector<std::string> kCrossroads = walled({
    "........",
    "..w.....",
    ".S.~....",
    "........",
    "........",
    "........",
    "........",
    "........",
});

}  // namespace

TEST_CASE("Craft: the actions are down, up, left, right, use, in that order") {
  CraftWorld world = small_world(kCrossroads, 3, 3, "down");
  REQUIRE(world.num_actions() == 5);
  CHECK(world.action_name(0) == "down");
  CHECK(world.action_name(1) == "up");
  CHECK(world.action_name(2) == "left");
  CHECK(world.action_name(3) == "right");
  CHECK(world.action_name(4) == "use");
  CHECK_THROWS_AS(world.action_name(5), ActionOutOfRange);
  CHECK_THROWS_AS(world.step(5), ActionOutOfRange);
}

TEST_CASE("Craft: a move sets the facing, then moves one cell only onto an empty cell") {
  CraftWorld world = small_world(kCrossroads, 3, 3, "up");
  SECTION("onto an empty cell") {
    world.step(kCraftDown);
    CHECK(world.state().x == 3);
    CHECK(world.state().y == 4);
    CHECK(world.state().facing == kCraftDown);
  }
  SECTION("blocked by wood, stone and water: the facing still turns") {
    world.step(kCraftLeft);  // stone
    CHECK((world.state().x == 3 && world.state().y == 3));
    CHECK(world.state().facing == kCraftLeft);
    world.step(kCraftRight);  // water, no raft
    CHECK((world.state().x == 3 && world.state().y == 3));
    CHECK(world.state().facing == kCraftRight);
    world.step(kCraftUp);  // wood
    CHECK((world.state().x == 3 && world.state().y == 3));
    CHECK(world.state().facing == kCraftUp);
  }
  SECTION("the boundary ring stops the agent") {
    CraftWorld corner = small_world(kCrossroads, 1, 1, "down");
    corner.step(kCraftUp);
    corner.step(kCraftLeft);
    CHECK((corner.state().x == 1 && corner.state().y == 1));
    CHECK(corner.state().facing == kCraftLeft);
  }
  SECTION("a blocked move already facing the obstacle changes nothing") {
    world.step(kCraftUp);
    const Observation before = world.observe();
    CHECK(world.step(kCraftUp) == before);
  }
}

TEST_CASE("Craft: use grabs a primitive or a craftable lying on the grid") {
  CraftWorld world = small_world(walled({"........", ".wp.....", "........", "........", "........", "........",
                                         "........", "........"}),
                                 2, 3, "up");
  world.step(kCraftUse);
  CHECK(holding(world, "wood") == 1);
  CHECK(world.state().at(2, 2) == kCraftEmpty);
  world.step(kCraftRight);
  world.step(kCraftUp);
  world.step(kCraftUse);
  CHECK(holding(world, "plank") == 1);
  CHECK(world.state().at(3, 2) == kCraftEmpty);
  // Nothing is left to grab: use on an empty cell does nothing.
  const Observation before = world.observe();
  CHECK(world.step(kCraftUse) == before);
}

TEST_CASE("Craft: use on a workshop crafts every recipe made there whose ingredients are held") {
  const auto map = walled({"........", ".0.1.2..", "........", "........", "........", "........", "........",
                           "........"});
  SECTION("one output per recipe, ingredients consumed") {
    CraftWorld world = small_world(map, 2, 3, "up", {{"wood", 3}});
    world.step(kCraftUse);
    CHECK(holding(world, "plank") == 1);
    CHECK(holding(world, "wood") == 2);
  }
  SECTION("every recipe of the workshop at once") {
    CraftWorld world = small_world(map, 2, 3, "up", {{"wood", 1}, {"stick", 1}, {"iron", 1}, {"grass", 1}});
    world.step(kCraftUse);  // workshop0 makes plank, axe and rope
    CHECK(holding(world, "plank") == 1);
    CHECK(holding(world, "axe") == 1);
    CHECK(holding(world, "rope") == 1);
    CHECK(holding(world, "wood") == 0);
    CHECK(holding(world, "stick") == 0);
    CHECK(holding(world, "iron") == 0);
    CHECK(holding(world, "grass") == 0);
  }
  SECTION("a recipe made at another workshop is not crafted here") {
    CraftWorld world = small_world(map, 4, 3, "up", {{"wood", 1}});
    world.step(kCraftUse);  // workshop1: stick, not plank
    CHECK(holding(world, "stick") == 1);
    CHECK(holding(world, "plank") == 0);
  }
  SECTION("missing ingredients: nothing happens") {
    CraftWorld world = small_world(map, 6, 3, "up", {{"wood", 1}});
    const Observation before = world.observe();
    CHECK(world.step(kCraftUse) == before);  // bridge needs wood and iron
  }
  SECTION("the raft takes four planks and a cloth at workshop1") {
    CraftWorld world = small_world(map, 4, 3, "up", {{"plank", 4}, {"cloth", 1}});
    world.step(kCraftUse);
    CHECK(holding(world, "raft") == 1);
    CHECK(holding(world, "plank") == 0);
    CHECK(holding(world, "cloth") == 0);
  }
  SECTION("recipes are tried in file order against the inventory as it stands") {
    // bed (plank + grass) comes before raft in the file, so with grass held
    // it takes a plank first and the raft no longer has four.
    CraftWorld world = small_world(map, 4, 3, "up", {{"plank", 4}, {"cloth", 1}, {"grass", 1}});
    world.step(kCraftUse);
    CHECK(holding(world, "bed") == 1);
    CHECK(holding(world, "raft") == 0);
    CHECK(holding(world, "plank") == 3);
  }
}

TEST_CASE("Craft: use on water with a bridge empties it and spends the bridge") {
  SECTION("with a bridge") {
    CraftWorld world = small_world(kCrossroads, 3, 3, "right", {{"bridge", 2}});
    world.step(kCraftUse);
    CHECK(world.state().at(4, 3) == kCraftEmpty);
    CHECK(holding(world, "bridge") == 1);
    world.step(kCraftRight);
    CHECK(world.state().x == 4);
  }
  SECTION("without one") {
    CraftWorld world = small_world(kCrossroads, 3, 3, "right");
    const Observation before = world.observe();
    CHECK(world.step(kCraftUse) == before);
    CHECK(kind_name_at(world, 4, 3) == "water");
  }
}

TEST_CASE("Craft: use on stone with an axe empties it and keeps the axe") {
  SECTION("with an axe") {
    CraftWorld world = small_world(kCrossroads, 3, 3, "left", {{"axe", 1}});
    world.step(kCraftUse);
    CHECK(world.state().at(2, 3) == kCraftEmpty);
    CHECK(holding(world, "axe") == 1);
  }
  SECTION("without one") {
    CraftWorld world = small_world(kCrossroads, 3, 3, "left");
    const Observation before = world.observe();
    CHECK(world.step(kCraftUse) == before);
    CHECK(kind_name_at(world, 2, 3) == "stone");
  }
}

TEST_CASE("Craft: use on the boundary or an empty cell does nothing") {
  CraftWorld world = small_world(kCrossroads, 1, 1, "up", {{"axe", 1}, {"bridge", 1}});
  const Observation before = world.observe();
  CHECK(world.step(kCraftUse) == before);
  world.step(kCraftDown);
  const Observation on_empty = world.observe();
  CHECK(world.step(kCraftUse) == on_empty);
}

TEST_CASE("Craft: with a raft the agent sails onto water and keeps the raft") {
  const auto lake = walled({"........", ".~~.....", "........", "........", "........", "........", "........",
                            "........"});
  CraftWorld world = small_world(lake, 2, 3, "down", {{"raft", 1}});
  world.step(kCraftUp);
  CHECK((world.state().x == 2 && world.state().y == 2));
  CHECK(kind_name_at(world, 2, 2) == "water");  // sailing does not change the water
  CHECK_THAT(world.render(), Catch::Contains("facing up, on water"));
  world.step(kCraftRight);
  CHECK((world.state().x == 3 && world.state().y == 2));
  world.step(kCraftRight);  // back on land
  CHECK((world.state().x == 4 && world.state().y == 2));
  CHECK(holding(world, "raft") == 1);
  CHECK_THAT(world.render(), Catch::Contains("agent at x 4, y 2, facing right"));
}

TEST_CASE("Craft: the observation is the full state in a fixed layout") {
  CraftWorld world = small_world(kCrossroads, 3, 3, "left", {{"iron", 2}});
  const CraftCookbook& cookbook = *world.task().cookbook;
  const Observation observation = world.observe();
  // 100 cells, x, y, facing, then 5 primitives and 10 craftables.
  REQUIRE(world.observation_size() == 100 + 3 + 15);
  REQUIRE(observation.size() == world.observation_size());
  CHECK(observation[2 * 10 + 3] == *cookbook.find_kind("wood"));
  CHECK(observation[3 * 10 + 2] == *cookbook.find_kind("stone"));
  CHECK(observation[0] == cookbook.boundary());
  CHECK(observation[100] == 3);
  CHECK(observation[101] == 3);
  CHECK(observation[102] == kCraftLeft);
  CHECK(observation[103 + cookbook.inventory_slot(*cookbook.find_kind("iron"))] == 2);
  // Kinds are numbered in file order: empty, environment, primitives, craftables.
  CHECK(*cookbook.find_kind("boundary") == 1);
  CHECK(*cookbook.find_kind("iron") == 7);
  CHECK(*cookbook.find_kind("plank") == 12);
  CHECK(*cookbook.find_kind("raft") == 21);
  CHECK(cookbook.inventory_slot(*cookbook.find_kind("iron")) == 0);
  CHECK(cookbook.inventory_slot(*cookbook.find_kind("raft")) == 14);
  CHECK(cookbook.inventory_slot(cookbook.boundary()) == -1);
}

TEST_CASE("Craft: reset restores the initial state after any actions") {
  CraftWorld world = small_world(kCrossroads, 3, 3, "up", {{"axe", 1}});
  const Observation initial = world.reset();
  for (Action a : {kCraftUse, kCraftLeft, kCraftUse, kCraftLeft, kCraftDown}) world.step(a);
  CHECK(world.observe() != initial);
  CHECK(world.reset() == initial);
  CHECK(world.state() == world.task().initial);
}

TEST_CASE("Craft: render draws the kinds, the agent's facing and the inventory") {
  CraftWorld world = small_world(kCrossroads, 3, 3, "up", {{"iron", 2}, {"raft", 1}});
  const std::string picture = world.render();
  CHECK_THAT(picture, Catch::StartsWith("##########\n#........#\n#..w.....#\n#.S^~....#\n"));
  CHECK_THAT(picture, Catch::Contains("inventory: iron 2, raft 1\n"));
  world.step(kCraftDown);
  CHECK_THAT(world.render(), Catch::Contains("#.S.~....#\n#..v.....#\n"));
  CraftWorld empty_handed = small_world(kCrossroads, 3, 3, "right");
  CHECK_THAT(empty_handed.render(), Catch::Contains("#.S>~....#") && Catch::Contains("inventory: empty"));
}
