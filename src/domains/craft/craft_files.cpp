// Reading the Craft data files: the recipes file and the task files. Every
// problem is reported as an InputError naming the file, the field and the
// position, because these files are what users edit by hand.
#include <cstdlib>
#include <filesystem>

#include "detail/json_fields.h"
#include "plots/data_files.h"
#include "plots/domains/craft.h"

namespace plots {

namespace {

using detail::at;
using detail::indexed;

char parse_symbol(const nlohmann::json& value, const std::string& source, const std::string& field) {
  const std::string symbol = detail::expect_string(value, source, field);
  if (symbol.size() != 1) throw InputError(at(source, field) + " must be exactly one character, found " + detail::quoted(symbol));
  return symbol[0];
}

void parse_kind_list(const nlohmann::json& document, const std::string& list_name, CraftKindClass kind_class,
                     const std::string& source, CraftCookbook& cookbook) {
  const nlohmann::json& list = detail::require(document, list_name, source);
  detail::expect_array(list, source, list_name);
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string field = indexed(list_name, i);
    detail::expect_object(list[i], source, field);
    detail::expect_known_fields(list[i], {"name", "symbol"}, source, field);
    const std::string name = detail::expect_string(detail::require(list[i], "name", source, field), source, field + ".name");
    const char symbol = parse_symbol(detail::require(list[i], "symbol", source, field), source, field + ".symbol");
    cookbook.add_kind(name, symbol, kind_class, at(source, field));
  }
}

// "paper_table1": {"row": 1, "episodes": {"sketch": 92, "rmax": "30000+"}}:
// the task's row of the paper's Table 1; "N+" marks a lower bound.
PaperTableRow parse_paper_row(const nlohmann::json& value, const std::string& source) {
  const std::string field = "paper_table1";
  detail::expect_object(value, source, field);
  detail::expect_known_fields(value, {"row", "episodes"}, source, field);
  PaperTableRow row;
  const long long position = detail::expect_integer(detail::require(value, "row", source, field), source, field + ".row", 1, 1000);
  row.row = static_cast<int>(position);
  const nlohmann::json& episodes = detail::require(value, "episodes", source, field);
  detail::expect_object(episodes, source, field + ".episodes");
  for (const auto& member : episodes.items()) {
    const std::string cell = field + ".episodes." + member.key();
    PaperFigure figure;
    if (member.value().is_string()) {
      const std::string text = member.value().get<std::string>();
      char* end = nullptr;
      figure.episodes = std::strtod(text.c_str(), &end);
      figure.at_least = true;
      if (text.empty() || std::string(end) != "+" || !(figure.episodes > 0)) {
        throw InputError(at(source, cell) + " is " + detail::quoted(text) + "; a lower bound is written as a number and '+', e.g. \"30000+\"");
      }
    } else {
      figure.episodes = detail::expect_number(member.value(), source, cell);
      if (!(figure.episodes > 0)) throw InputError(at(source, cell) + " must be a positive number of episodes");
    }
    row.episodes[member.key()] = figure;
  }
  return row;
}

}  // namespace

CraftCookbook parse_craft_cookbook(const std::string& json_text, const std::string& source) {
  const detail::JsonDocument parsed = detail::parse_json(json_text, source);
  const nlohmann::json& document = parsed.value();
  detail::expect_object(document, source, "(top level)");
  detail::expect_known_fields(document, {"environment", "primitives", "recipes"}, source, "");

  CraftCookbook cookbook;
  parse_kind_list(document, "environment", CraftKindClass::environment, source, cookbook);
  parse_kind_list(document, "primitives", CraftKindClass::primitive, source, cookbook);

  const nlohmann::json& recipes = detail::require(document, "recipes", source);
  detail::expect_array(recipes, source, "recipes");
  // Outputs first, so an ingredient may be a craftable defined further down
  // (ladder needs stick, which another recipe makes).
  for (std::size_t i = 0; i < recipes.size(); ++i) {
    const std::string field = indexed("recipes", i);
    detail::expect_object(recipes[i], source, field);
    detail::expect_known_fields(recipes[i], {"output", "symbol", "at", "ingredients"}, source, field);
    const std::string output =
        detail::expect_string(detail::require(recipes[i], "output", source, field), source, field + ".output");
    const char symbol = parse_symbol(detail::require(recipes[i], "symbol", source, field), source, field + ".symbol");
    // One recipe per craftable: a second one would be a second kind of the
    // same name, which add_kind refuses.
    cookbook.add_kind(output, symbol, CraftKindClass::craftable, at(source, field + ".output"));
  }
  for (std::size_t i = 0; i < recipes.size(); ++i) {
    const std::string field = indexed("recipes", i);
    CraftRecipe recipe;
    recipe.output = *cookbook.find_kind(recipes[i]["output"].get<std::string>());

    const std::string workshop = detail::expect_string(detail::require(recipes[i], "at", source, field), source, field + ".at");
    const auto workshop_kind = cookbook.find_kind(workshop);
    if (!workshop_kind || cookbook.kind(*workshop_kind).kind_class != CraftKindClass::environment ||
        workshop == "boundary" || workshop == "water" || workshop == "stone") {
      throw InputError(at(source, field + ".at") + " is " + detail::quoted(workshop) +
                       ", which is not a workshop: it must name an environment kind other than boundary, water "
                       "and stone");
    }
    recipe.workshop = *workshop_kind;

    const nlohmann::json& ingredients = detail::require(recipes[i], "ingredients", source, field);
    detail::expect_object(ingredients, source, field + ".ingredients");
    if (ingredients.empty()) throw InputError(at(source, field + ".ingredients") + " is empty; a recipe needs at least one ingredient");
    for (const auto& member : ingredients.items()) {
      const std::string ingredient_field = field + ".ingredients." + member.key();
      const auto item = cookbook.find_kind(member.key());
      if (!item || cookbook.inventory_slot(*item) < 0) {
        throw InputError(at(source, ingredient_field) + ": " + detail::quoted(member.key()) +
                         " is not a primitive or craftable of this file");
      }
      const long long needed = detail::expect_integer(member.value(), source, ingredient_field, 1, 1000000);
      recipe.ingredients.emplace_back(*item, static_cast<std::int32_t>(needed));
    }
    cookbook.add_recipe(std::move(recipe));
  }
  cookbook.finish(source);
  return cookbook;
}

CraftCookbook load_craft_cookbook(const std::string& path) { return parse_craft_cookbook(read_text_file(path), path); }

CraftTask parse_craft_task(const std::string& json_text, const std::string& source, const std::string& name,
                           std::shared_ptr<const CraftCookbook> cookbook) {
  if (!cookbook) throw Error("parse_craft_task: no cookbook given");
  const detail::JsonDocument parsed = detail::parse_json(json_text, source);
  const nlohmann::json& document = parsed.value();
  detail::expect_object(document, source, "(top level)");
  detail::expect_known_fields(document, {"description", "recipes", "map", "start", "inventory", "expert", "paper_table1"}, source,
                        "");

  CraftTask task;
  task.name = name;
  task.source = source;
  task.cookbook = cookbook;
  task.description = detail::expect_string(detail::require(document, "description", source), source, "description");
  if (auto it = document.find("recipes"); it != document.end()) detail::expect_string(*it, source, "recipes");

  // The map: 10 strings of 10 symbols, the outer ring all boundary.
  const nlohmann::json& map = detail::require(document, "map", source);
  detail::expect_array(map, source, "map");
  if (map.size() != static_cast<std::size_t>(kCraftGridSize)) {
    throw InputError(at(source, "map") + " has " + std::to_string(map.size()) + " rows; the grid is " +
                     std::to_string(kCraftGridSize) + " x " + std::to_string(kCraftGridSize));
  }
  const CraftKind boundary = cookbook->boundary();
  const char boundary_symbol = cookbook->kind(boundary).symbol;
  for (int y = 0; y < kCraftGridSize; ++y) {
    const std::string field = indexed("map", static_cast<std::size_t>(y));
    const std::string row = detail::expect_string(map[static_cast<std::size_t>(y)], source, field);
    if (row.size() != static_cast<std::size_t>(kCraftGridSize)) {
      throw InputError(at(source, field) + " has " + std::to_string(row.size()) + " columns; every row has " +
                       std::to_string(kCraftGridSize));
    }
    for (int x = 0; x < kCraftGridSize; ++x) {
      const char symbol = row[static_cast<std::size_t>(x)];
      const std::string where = at(source, field) + " column " + std::to_string(x);
      const auto kind = cookbook->find_symbol(symbol);
      if (!kind) {
        throw InputError(where + ": unknown symbol " + detail::quoted(std::string(1, symbol)) +
                         " (no kind of the recipes file uses it; '.' is an empty cell)");
      }
      const bool ring = x == 0 || y == 0 || x == kCraftGridSize - 1 || y == kCraftGridSize - 1;
      if (ring && *kind != boundary) {
        throw InputError(where + ": the outer ring must be boundary (" + detail::quoted(std::string(1, boundary_symbol)) + "), found " +
                         detail::quoted(std::string(1, symbol)));
      }
      task.initial.at(x, y) = *kind;
    }
  }

  // The start: an empty cell inside the ring, and a facing.
  const nlohmann::json& start = detail::require(document, "start", source);
  detail::expect_object(start, source, "start");
  detail::expect_known_fields(start, {"x", "y", "facing"}, source, "start");
  // Inside the boundary ring.
  const long long x =
      detail::expect_integer(detail::require(start, "x", source, "start"), source, "start.x", 1, kCraftGridSize - 2);
  const long long y =
      detail::expect_integer(detail::require(start, "y", source, "start"), source, "start.y", 1, kCraftGridSize - 2);
  task.initial.x = static_cast<int>(x);
  task.initial.y = static_cast<int>(y);
  if (task.initial.at(task.initial.x, task.initial.y) != kCraftEmpty) {
    throw InputError(at(source, "start") + " (x " + std::to_string(x) + ", y " + std::to_string(y) + ") is on " +
                     detail::quoted(cookbook->kind(task.initial.at(task.initial.x, task.initial.y)).name) +
                     "; the agent must start on an empty cell");
  }
  const std::string facing = detail::expect_string(detail::require(start, "facing", source, "start"), source, "start.facing");
  const auto facing_action = craft_action_from_name(facing);
  if (!facing_action || *facing_action == kCraftUse) {
    throw InputError(at(source, "start.facing") + " is " + detail::quoted(facing) + "; it must be down, up, left or right");
  }
  task.initial.facing = *facing_action;

  // The inventory: counts by item name, zero for the items not named.
  task.initial.inventory.assign(cookbook->items().size(), 0);
  if (auto it = document.find("inventory"); it != document.end()) {
    detail::expect_object(*it, source, "inventory");
    for (const auto& member : it->items()) {
      const std::string field = "inventory." + member.key();
      const auto item = cookbook->find_kind(member.key());
      if (!item || cookbook->inventory_slot(*item) < 0) {
        throw InputError(at(source, field) + ": " + detail::quoted(member.key()) + " is not a primitive or craftable of the recipes file");
      }
      const long long amount = detail::expect_integer(member.value(), source, field, 0, 1000000);
      task.initial.inventory[static_cast<std::size_t>(cookbook->inventory_slot(*item))] = static_cast<std::int32_t>(amount);
    }
  }

  // The expert plan: blocks of {subtask, actions}.
  const nlohmann::json& expert = detail::require(document, "expert", source);
  detail::expect_array(expert, source, "expert");
  if (expert.empty()) throw InputError(at(source, "expert") + " is empty; the expert plan records the demonstration");
  for (std::size_t b = 0; b < expert.size(); ++b) {
    const std::string field = indexed("expert", b);
    detail::expect_object(expert[b], source, field);
    detail::expect_known_fields(expert[b], {"subtask", "actions"}, source, field);
    ExpertBlock block;
    block.label = detail::expect_string(detail::require(expert[b], "subtask", source, field), source, field + ".subtask");
    if (block.label.empty()) throw InputError(at(source, field + ".subtask") + " is an empty label");
    const nlohmann::json& actions = detail::require(expert[b], "actions", source, field);
    detail::expect_array(actions, source, field + ".actions");
    if (actions.empty()) throw InputError(at(source, field + ".actions") + " is empty; every subtask needs at least one action");
    for (std::size_t i = 0; i < actions.size(); ++i) {
      const std::string action_field = indexed(field + ".actions", i);
      const std::string action_name = detail::expect_string(actions[i], source, action_field);
      const auto action = craft_action_from_name(action_name);
      if (!action) {
        throw InputError(at(source, action_field) + " is " + detail::quoted(action_name) +
                         ", not an action; the actions are down, up, left, right, use");
      }
      block.actions.push_back(*action);
    }
    task.expert.push_back(std::move(block));
  }
  if (auto it = document.find("paper_table1"); it != document.end()) task.paper_table1 = parse_paper_row(*it, source);
  return task;
}

CraftTask load_craft_task(const std::string& path) {
  namespace fs = std::filesystem;
  const std::string text = read_text_file(path);
  const detail::JsonDocument parsed = detail::parse_json(text, path);
  const nlohmann::json& document = parsed.value();
  std::string recipes = "../recipes.json";
  if (document.is_object()) {
    if (auto it = document.find("recipes"); it != document.end()) recipes = detail::expect_string(*it, path, "recipes");
  }
  const fs::path recipes_path = fs::path(path).parent_path() / recipes;
  auto cookbook = std::make_shared<const CraftCookbook>(load_craft_cookbook(recipes_path.lexically_normal().string()));
  return parse_craft_task(text, path, fs::path(path).stem().string(), std::move(cookbook));
}

}  // namespace plots
