// Small worlds for the Craft tests: a task built from map rows in code, on
// the shipped recipes, so each rule can be checked in a world made for it.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "plots/data_files.h"
#include "plots/domains/craft.h"

namespace plots::testing {

inline std::shared_ptr<const CraftCookbook> shipped_cookbook() {
  static const auto cookbook = std::make_shared<const CraftCookbook>(load_craft_cookbook(data_path("craft/recipes.json")));
  return cookbook;
}

// The JSON text of a task with this map, start and inventory; the expert
// plan is one `use` (the tests step the world themselves).
inline std::string task_json(const std::vector<std::string>& map, int x, int y, const std::string& facing,
                             const nlohmann::json& inventory = nlohmann::json::object()) {
  nlohmann::json document;
  document["description"] = "test world";
  document["map"] = map;
  document["start"] = {{"x", x}, {"y", y}, {"facing", facing}};
  document["inventory"] = inventory;
  document["expert"] = nlohmann::json::array({{{"subtask", "poke"}, {"actions", {"use"}}}});
  return document.dump();
}

inline CraftWorld small_world(const std::vector<std::string>& map, int x, int y, const std::string& facing,
                              const nlohmann::json& inventory = nlohmann::json::object(),
                              std::shared_ptr<const CraftCookbook> cookbook = shipped_cookbook()) {
  auto task = std::make_shared<const CraftTask>(
      parse_craft_task(task_json(map, x, y, facing, inventory), "test.json", "test", std::move(cookbook)));
  CraftWorld world(task);
  world.reset();
  return world;
}

// An inventory count by item name.
inline int holding(const CraftWorld& world, const std::string& item) {
  const CraftCookbook& cookbook = *world.task().cookbook;
  return world.state().inventory[static_cast<std::size_t>(cookbook.inventory_slot(*cookbook.find_kind(item)))];
}

inline std::string kind_name_at(const CraftWorld& world, int x, int y) {
  return world.task().cookbook->kind(world.state().at(x, y)).name;
}

// A 10 x 10 map: a boundary ring around eight interior rows given here.
inline std::vector<std::string> walled(const std::vector<std::string>& interior) {
  std::vector<std::string> map{"##########"};
  for (const std::string& row : interior) map.push_back("#" + row + "#");
  map.push_back("##########");
  return map;
}

}  // namespace plots::testing
