// The Craft data files: recipes and tasks come from files read at run time,
// bad files are refused with the file, the field and the position, and a new
// task file becomes a new environment without recompiling.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "craft_test_support.h"
#include "support/test_support.h"

using namespace plots;
using namespace plots::testing;
using Catch::Contains;

namespace {

const std::vector<std::string> kOpenField = walled({
    "........",
    "..w.0...",
    "........",
    "........",
    "........",
    "........",
    "........",
    "........",
});

// The InputError message for a task text, or "" if it was accepted.
std::string task_rejection(const std::string& json) {
  try {
    parse_craft_task(json, "bad_task.json", "bad_task", shipped_cookbook());
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string task_rejection(const nlohmann::json& document) { return task_rejection(document.dump()); }

// The agent at (3, 3) faces the wood at (3, 2); workshop0 is at (5, 2).
nlohmann::json good_task() { return nlohmann::json::parse(task_json(kOpenField, 3, 3, "up")); }

std::string cookbook_rejection(const std::string& json) {
  try {
    parse_craft_cookbook(json, "bad_recipes.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// A recipes file with two kinds of wall, a primitive and two recipes that
// chain at one workshop, so one `use` turns sap into syrup via sugar.
const char* const kMapleRecipes = R"({
  "environment": [{"name": "boundary", "symbol": "#"}, {"name": "press", "symbol": "P"}],
  "primitives": [{"name": "sap", "symbol": "s"}],
  "recipes": [
    {"output": "sugar", "symbol": "u", "at": "press", "ingredients": {"sap": 2}},
    {"output": "syrup", "symbol": "y", "at": "press", "ingredients": {"sugar": 1}}
  ]
})";

void write_file(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path);
  out << text;
}

}  // namespace

TEST_CASE("Craft: the shipped recipes file defines the original world plus the raft") {
  const CraftCookbook& cookbook = *shipped_cookbook();
  CHECK(cookbook.num_kinds() == 1 + 6 + 5 + 10);
  CHECK(cookbook.items().size() == 15);
  REQUIRE(cookbook.recipes().size() == 10);
  const CraftRecipe& plank = cookbook.recipes()[0];
  CHECK(cookbook.kind(plank.output).name == "plank");
  CHECK(cookbook.kind(plank.workshop).name == "workshop0");
  REQUIRE(plank.ingredients.size() == 1);
  CHECK(cookbook.kind(plank.ingredients[0].first).name == "wood");
  const CraftRecipe& raft = cookbook.recipes().back();
  CHECK(cookbook.kind(raft.output).name == "raft");
  CHECK(cookbook.kind(raft.workshop).name == "workshop1");
  CHECK(cookbook.is_workshop(*cookbook.find_kind("workshop2")));
  CHECK(!cookbook.is_workshop(*cookbook.find_kind("water")));
  CHECK(cookbook.kind(*cookbook.find_symbol('~')).name == "water");
}

TEST_CASE("Craft: recipes come from the file, so a new recipe needs no code") {
  auto cookbook = std::make_shared<const CraftCookbook>(parse_craft_cookbook(kMapleRecipes, "maple.json"));
  const auto grove = walled({"........", ".ssP....", "........", "........", "........", "........", "........",
                             "........"});
  CraftWorld world = small_world(grove, 2, 3, "up", nlohmann::json::object(), cookbook);
  world.step(kCraftUse);  // sap at (2, 2)
  world.step(kCraftRight);
  world.step(kCraftUp);
  world.step(kCraftUse);  // sap at (3, 2)
  CHECK(holding(world, "sap") == 2);
  world.step(kCraftRight);
  world.step(kCraftUp);
  world.step(kCraftUse);  // the press: sugar from the sap, then syrup from that sugar, in one use
  CHECK(holding(world, "sap") == 0);
  CHECK(holding(world, "sugar") == 0);
  CHECK(holding(world, "syrup") == 1);
  CHECK(world.observation_size() == 100 + 3 + 3);
  CHECK_THAT(world.render(), Contains("#...P....#\n#...^....#\n"));
}

TEST_CASE("Craft: bad recipes files are refused with file, field and position") {
  CHECK_THAT(cookbook_rejection("{"), Contains("bad_recipes.json") && Contains("malformed JSON"));
  CHECK_THAT(cookbook_rejection(R"({"primitives": [], "recipes": []})"), Contains("field 'environment' is missing"));
  CHECK_THAT(cookbook_rejection(R"({"environment": [], "primitives": [], "recipes": [], "recipies": []})"),
             Contains("field 'recipies' is not a known field"));
  CHECK_THAT(cookbook_rejection(R"({"environment": [], "environment": [], "primitives": [], "recipes": []})"),
             Contains("bad_recipes.json: field 'environment' is given twice"));
  CHECK_THAT(cookbook_rejection(R"({"environment": [{"name": "water", "symbol": "~"}], "primitives": [], "recipes": []})"),
             Contains("must include 'boundary'"));
  CHECK_THAT(cookbook_rejection(R"({"environment": [{"name": "boundary", "symbol": "##"}], "primitives": [], "recipes": []})"),
             Contains("field 'environment[0].symbol' must be exactly one character"));
  CHECK_THAT(cookbook_rejection(R"({"environment": [{"name": "boundary", "symbol": "#"}, {"name": "wall", "symbol": "#"}],
                                    "primitives": [], "recipes": []})"),
             Contains("field 'environment[1]'") && Contains("already used by kind 'boundary'"));
  CHECK_THAT(cookbook_rejection(R"({"environment": [{"name": "boundary", "symbol": "#"}],
                                    "primitives": [{"name": "vine", "symbol": "v"}], "recipes": []})"),
             Contains("field 'primitives[0]'") && Contains("reserved"));
  CHECK_THAT(cookbook_rejection(R"({"environment": [{"name": "boundary", "symbol": "#"}],
                                    "primitives": [{"name": "wood", "symbol": "w"}, {"name": "wood", "symbol": "W"}], "recipes": []})"),
             Contains("field 'primitives[1]'") && Contains("kind 'wood' is defined twice"));
  const std::string base = R"({"environment": [{"name": "boundary", "symbol": "#"}, {"name": "bench", "symbol": "B"}],
                               "primitives": [{"name": "wood", "symbol": "w"}], "recipes": [)";
  CHECK_THAT(cookbook_rejection(base + R"({"output": "plank", "symbol": "p", "at": "forge", "ingredients": {"wood": 1}}]})"),
             Contains("field 'recipes[0].at' is 'forge', which is not a workshop"));
  CHECK_THAT(cookbook_rejection(base + R"({"output": "plank", "symbol": "p", "at": "boundary", "ingredients": {"wood": 1}}]})"),
             Contains("field 'recipes[0].at' is 'boundary', which is not a workshop"));
  CHECK_THAT(cookbook_rejection(base + R"({"output": "plank", "symbol": "p", "at": "bench", "ingredients": {"stone": 1}}]})"),
             Contains("field 'recipes[0].ingredients.stone'") && Contains("not a primitive or craftable"));
  CHECK_THAT(cookbook_rejection(base + R"({"output": "plank", "symbol": "p", "at": "bench", "ingredients": {"wood": 0}}]})"),
             Contains("field 'recipes[0].ingredients.wood' is 0"));
  CHECK_THAT(cookbook_rejection(base + R"({"output": "plank", "symbol": "p", "at": "bench", "ingredients": {}}]})"),
             Contains("field 'recipes[0].ingredients' is empty"));
  CHECK_THAT(cookbook_rejection(base + R"({"output": "plank", "symbol": "p", "at": "bench", "ingredients": {"wood": 1}},
                                          {"output": "plank", "symbol": "q", "at": "bench", "ingredients": {"wood": 2}}]})"),
             Contains("field 'recipes[1].output'") && Contains("kind 'plank' is defined twice"));
  CHECK_THAT(cookbook_rejection(base + R"({"output": "plank", "symbol": "p", "at": "bench"}]})"),
             Contains("field 'recipes[0].ingredients' is missing"));
  CHECK_THAT(cookbook_rejection(R"({"environment": [{"name": "boundary", "symbol": "#"}, {"name": "axe", "symbol": "A"}],
                                    "primitives": [], "recipes": []})"),
             Contains("'axe' must be a primitive or craftable"));
}

TEST_CASE("Craft: a well-formed task file loads, with start, inventory and expert plan") {
  nlohmann::json document = good_task();
  document["inventory"] = {{"iron", 2}};
  document["expert"] = {{{"subtask", "a"}, {"actions", {"up", "use"}}}, {{"subtask", "b"}, {"actions", {"left"}}}};
  const CraftTask task = parse_craft_task(document.dump(), "t.json", "t", shipped_cookbook());
  CHECK(task.name == "t");
  CHECK(task.description == "test world");
  CHECK((task.initial.x == 3 && task.initial.y == 3));
  CHECK(task.initial.facing == kCraftUp);
  CHECK(task.initial.inventory[0] == 2);
  CHECK(task.expert_plan() == std::vector<Action>{kCraftUp, kCraftUse, kCraftLeft});
  const SketchAnnotation structure = task.expert_structure();
  CHECK(*structure.sketch == std::vector<std::string>{"a", "b"});
  CHECK(*structure.alignment == std::vector<std::size_t>{0, 2});
}

TEST_CASE("Craft: bad task files are refused with file, field and position") {
  CHECK_THAT(task_rejection(std::string("{\"map\": [")), Contains("bad_task.json") && Contains("malformed JSON"));
  CHECK_THAT(task_rejection(std::string("[]")), Contains("must be an object"));

  auto without = [](const std::string& field) {
    nlohmann::json document = good_task();
    document.erase(field);
    return task_rejection(document);
  };
  CHECK_THAT(without("description"), Contains("field 'description' is missing"));
  CHECK_THAT(without("map"), Contains("field 'map' is missing"));
  CHECK_THAT(without("start"), Contains("field 'start' is missing"));
  CHECK_THAT(without("expert"), Contains("field 'expert' is missing"));
  CHECK(without("inventory").empty());  // optional

  auto with = [](const std::function<void(nlohmann::json&)>& change) {
    nlohmann::json document = good_task();
    change(document);
    return task_rejection(document);
  };
  CHECK_THAT(with([](auto& d) { d["inventroy"] = nlohmann::json::object(); }),
             Contains("field 'inventroy' is not a known field"));
  CHECK_THAT(with([](auto& d) { d["map"][3] = "#.S.X....#"; }),
             Contains("bad_task.json: field 'map[3]' column 4: unknown symbol 'X'"));
  CHECK_THAT(with([](auto& d) { d["map"][3] = "#..#"; }), Contains("field 'map[3]' has 4 columns"));
  CHECK_THAT(with([](auto& d) { d["map"].erase(9); }), Contains("field 'map' has 9 rows"));
  CHECK_THAT(with([](auto& d) { d["map"][2] = 7; }), Contains("field 'map[2]' must be a string"));
  CHECK_THAT(with([](auto& d) { d["map"][0] = "####.#####"; }),
             Contains("field 'map[0]' column 4: the outer ring must be boundary ('#'), found '.'"));
  CHECK_THAT(with([](auto& d) { d["map"][5] = "w........#"; }), Contains("field 'map[5]' column 0: the outer ring"));
  CHECK_THAT(with([](auto& d) { d["start"]["x"] = 9; }), Contains("field 'start.x' is 9, outside the range 1 .. 8"));
  CHECK_THAT(with([](auto& d) { d["start"]["x"] = 18446744073709551615ULL; }),
             Contains("field 'start.x' is 18446744073709551615, outside the range 1 .. 8"));
  CHECK_THAT(task_rejection(std::string(R"({"description": "a", "description": "b"})")),
             Contains("bad_task.json: field 'description' is given twice"));
  CHECK_THAT(with([](auto& d) { d["inventory"] = {{"wo\x1b[2Jod", 1}}; }), Contains("'inventory.wo\\u001b[2Jod'"));
  CHECK_THAT(with([](auto& d) { d["start"]["y"] = 2; }), Contains("field 'start' (x 3, y 2) is on 'wood'"));
  CHECK_THAT(with([](auto& d) { d["start"]["y"] = "3"; }), Contains("field 'start.y' must be an integer"));
  CHECK_THAT(with([](auto& d) { d["start"]["facing"] = "use"; }), Contains("field 'start.facing' is 'use'"));
  CHECK_THAT(with([](auto& d) { d["start"]["facing"] = "north"; }), Contains("it must be down, up, left or right"));
  CHECK_THAT(with([](auto& d) { d["inventory"] = {{"water", 1}}; }),
             Contains("field 'inventory.water': 'water' is not a primitive or craftable"));
  CHECK_THAT(with([](auto& d) { d["inventory"] = {{"wood", -1}}; }), Contains("field 'inventory.wood' is -1"));
  CHECK_THAT(with([](auto& d) { d["expert"] = nlohmann::json::array(); }), Contains("field 'expert' is empty"));
  CHECK_THAT(with([](auto& d) {
               d["expert"] = nlohmann::json::array();
               for (int b = 0; b < 4; ++b) d["expert"].push_back({{"subtask", "s"}, {"actions", {"up"}}});
               d["expert"].push_back({{"subtask", "s"}, {"actions", {"up", "left", "jump"}}});
             }),
             Contains("bad_task.json: field 'expert[4].actions[2]' is 'jump', not an action"));
  CHECK_THAT(with([](auto& d) { d["expert"][0]["actions"] = nlohmann::json::array(); }),
             Contains("field 'expert[0].actions' is empty"));
  CHECK_THAT(with([](auto& d) { d["expert"][0]["subtask"] = ""; }), Contains("field 'expert[0].subtask' is an empty label"));
  CHECK_THAT(with([](auto& d) { d["expert"][0].erase("subtask"); }), Contains("field 'expert[0].subtask' is missing"));
  CHECK_THAT(with([](auto& d) { d["recipes"] = 3; }), Contains("field 'recipes' must be a string"));
}

TEST_CASE("Craft: a task file names its recipes file relative to itself") {
  namespace fs = std::filesystem;
  const fs::path folder = scratch_path("craft_recipes_lookup");
  fs::remove_all(folder);
  write_file(folder / "maple.json", kMapleRecipes);
  nlohmann::json document = nlohmann::json::parse(
      task_json(walled({"........", ".ssP....", "........", "........", "........", "........", "........",
                        "........"}),
                1, 3, "up"));
  document["recipes"] = "../maple.json";
  write_file(folder / "tasks" / "grove.json", document.dump());
  const CraftTask task = load_craft_task((folder / "tasks" / "grove.json").string());
  CHECK(task.name == "grove");
  CHECK(task.cookbook->find_kind("syrup").has_value());

  document["recipes"] = "../missing.json";
  write_file(folder / "tasks" / "grove.json", document.dump());
  CHECK_THROWS_WITH(load_craft_task((folder / "tasks" / "grove.json").string()),
                    Contains("missing.json") && Contains("cannot open"));
}

TEST_CASE("Craft: every task file of a folder is registered, broken ones with their error") {
  namespace fs = std::filesystem;
  const fs::path folder = scratch_path("craft_registry");
  fs::remove_all(folder);
  write_file(folder / "recipes.json", read_text_file(data_path("craft/recipes.json")));
  nlohmann::json document = good_task();
  document["description"] = "take the wood";
  write_file(folder / "tasks" / "woodcut.json", document.dump());
  document["map"][2] = "#..w.X...#";
  write_file(folder / "tasks" / "broken.json", document.dump());
  write_file(folder / "tasks" / "notes.txt", "not a task");

  Registry registry;
  register_craft_tasks(registry, (folder / "tasks").string());
  CHECK(registry.environment_names() == std::vector<std::string>{"broken", "woodcut"});

  const EnvironmentEntry& woodcut = registry.environment("woodcut");
  CHECK(woodcut.description == "craft: take the wood");
  CHECK(woodcut.demo_file == "woodcut.json");
  const Demonstration demo = woodcut.record_demo();
  CHECK(demo.environment == "woodcut");
  CHECK(demo.horizon() == 1);
  auto world = woodcut.make();
  CHECK(world->reset() == demo.observations[0]);

  const EnvironmentEntry& broken = registry.environment("broken");
  CHECK_THAT(broken.description, Contains("invalid") && Contains("map[2]' column 5: unknown symbol 'X'"));
  CHECK_THROWS_AS(broken.make(), InputError);
  CHECK_THROWS_WITH(broken.record_demo(), Contains("broken.json: field 'map[2]' column 5"));

  CHECK_THROWS_WITH(register_craft_tasks(registry, (folder / "nowhere").string()), Contains("not a directory"));
}

TEST_CASE("Craft: a new task file is a new environment for the tools, without recompiling") {
  namespace fs = std::filesystem;
  const fs::path data = scratch_path("craft_new_task_data");
  fs::remove_all(data);
  write_file(data / "craft" / "recipes.json", read_text_file(data_path("craft/recipes.json")));
  fs::create_directories(data / "demos");
  fs::copy_file(data_path("demos/chain.json"), data / "demos" / "chain.json");
  nlohmann::json document = good_task();
  document["description"] = "a plank from the only tree";
  document["expert"] = {{{"subtask", "get_wood"}, {"actions", {"use"}}},
                        {{"subtask", "make0"}, {"actions", {"right", "right", "up", "use"}}}};
  write_file(data / "craft" / "tasks" / "sawpit.json", document.dump());

  const std::string environment = "PLOTS_DATA_DIR='" + data.string() + "' ";
  const CommandResult list = run_command(environment + PLOTS_RUN_PATH + " --list");
  CHECK(list.exit_code == 0);
  CHECK_THAT(list.output, Contains("sawpit") && Contains("a plank from the only tree"));

  const CommandResult write = run_command(environment + PLOTS_DEMOS_PATH + " --write --env sawpit");
  REQUIRE(write.exit_code == 0);
  CHECK_THAT(write.output, Contains("H = 5"));
  const Demonstration demo = load_demonstration((data / "demos" / "sawpit.json").string());
  CHECK(*demo.sketch() == std::vector<std::string>{"get_wood", "make0"});
  CHECK(*demo.alignment() == std::vector<std::size_t>{0, 1});

  const CommandResult run = run_command(environment + PLOTS_RUN_PATH + " --env sawpit --agent bps --seed 2 --quiet");
  CHECK(run.exit_code == 0);

  // A broken task file: the tool names the problem, and other environments still work.
  document["expert"][1]["actions"][3] = "craft";
  write_file(data / "craft" / "tasks" / "sawpit.json", document.dump());
  const CommandResult broken = run_command(environment + PLOTS_RUN_PATH + " --env sawpit --quiet");
  CHECK(broken.exit_code == 2);
  CHECK_THAT(broken.output, Contains("sawpit.json: field 'expert[1].actions[3]' is 'craft', not an action"));
  CHECK(run_command(environment + PLOTS_RUN_PATH + " --env chain --quiet").exit_code == 0);
}
