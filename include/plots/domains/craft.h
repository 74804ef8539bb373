// The Craft world of Andreas, Klein and Levine (ICML 2017), the discrete
// domain of the PLOTS paper's Island and Gem tasks: a 10 x 10 grid walled by
// a boundary ring, an agent that moves (down, up, left, right) and `use`s the
// cell it faces to gather resources, craft at workshops, bridge water and
// break stone. Everything a user may want to change is data, read at run
// time: the kinds and recipes (data/craft/recipes.json) and one task file per
// environment (data/craft/tasks/NAME.json: the map, the start, the initial
// inventory and the expert plan that records the demonstration). Adding a
// task file adds an environment, without recompiling. The rules, the file
// formats and the observation layout are documented in docs/craft.md.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "plots/demonstration.h"
#include "plots/environment.h"
#include "plots/export.h"
#include "plots/registry.h"

namespace plots {

// A kind of thing a grid cell can hold or the inventory can count. Kind 0 is
// the empty cell; the others are numbered in the order of the recipes file:
// environment kinds, then primitives, then craftables.
using CraftKind = std::int32_t;
inline constexpr CraftKind kCraftEmpty = 0;

enum class CraftKindClass { empty, environment, primitive, craftable };

// The grid is 10 x 10, as in the original world; the outer ring is boundary.
inline constexpr int kCraftGridSize = 10;
inline constexpr std::size_t kCraftCells = static_cast<std::size_t>(kCraftGridSize * kCraftGridSize);

// The five actions, in the original order. A direction is the action that
// moves that way, so `facing` and the move actions share these numbers.
enum CraftAction : Action { kCraftDown = 0, kCraftUp = 1, kCraftLeft = 2, kCraftRight = 3, kCraftUse = 4 };
inline constexpr int kCraftNumActions = 5;
inline constexpr std::array<const char*, kCraftNumActions> kCraftActionNames = {"down", "up", "left", "right", "use"};

// The action with this name, or nullopt.
PLOTS_API std::optional<Action> craft_action_from_name(const std::string& name);

struct PLOTS_API CraftRecipe {
  CraftKind output = kCraftEmpty;
  CraftKind workshop = kCraftEmpty;                             // the environment kind where it is made
  std::vector<std::pair<CraftKind, std::int32_t>> ingredients;  // (item, count), count >= 1
};

// The world's vocabulary: every kind with its name and map symbol, and the
// recipes in file order (the order in which a workshop tries them).
class PLOTS_API CraftCookbook {
 public:
  struct KindInfo {
    std::string name;
    char symbol = '.';
    CraftKindClass kind_class = CraftKindClass::empty;
  };

  // Adds a kind and returns its number; throws InputError (prefixed with
  // `where`) if the name or the symbol is taken or the symbol is reserved
  // ('.' is the empty cell, v ^ < > draw the agent).
  CraftKind add_kind(const std::string& name, char symbol, CraftKindClass kind_class, const std::string& where);
  // Appends a recipe; the kinds must exist (the loader checks them).
  void add_recipe(CraftRecipe recipe);

  std::size_t num_kinds() const { return kinds_.size(); }
  const KindInfo& kind(CraftKind kind) const { return kinds_.at(static_cast<std::size_t>(kind)); }
  std::optional<CraftKind> find_kind(const std::string& name) const;
  std::optional<CraftKind> find_symbol(char symbol) const;
  const std::vector<CraftRecipe>& recipes() const { return recipes_; }

  // Items are the kinds an inventory counts: primitives and craftables, in
  // kind order. inventory_slot(kind) is the kind's index among them, or -1.
  const std::vector<CraftKind>& items() const { return items_; }
  int inventory_slot(CraftKind kind) const;
  bool is_workshop(CraftKind kind) const;
  bool is_grabbable(CraftKind kind) const;

  // The kinds the rules refer to by name; nullopt when the recipes file does
  // not define them (the rule then never applies). boundary is required.
  CraftKind boundary() const { return *boundary_; }
  std::optional<CraftKind> water() const { return find_kind("water"); }
  std::optional<CraftKind> stone() const { return find_kind("stone"); }
  std::optional<CraftKind> bridge() const { return find_kind("bridge"); }
  std::optional<CraftKind> axe() const { return find_kind("axe"); }
  std::optional<CraftKind> raft() const { return find_kind("raft"); }

  // Throws InputError (prefixed with `where`) unless the kinds the rules need
  // are consistent: boundary exists and is an environment kind, and rule
  // items (bridge, axe, raft) are items if present. Sets boundary().
  void finish(const std::string& where);

 private:
  std::vector<KindInfo> kinds_{KindInfo{"empty", '.', CraftKindClass::empty}};
  std::vector<CraftRecipe> recipes_;
  std::vector<CraftKind> items_;
  std::vector<int> slots_{-1};
  std::optional<CraftKind> boundary_;
};

// Reads a recipes file (format in docs/craft.md). Throws InputError naming
// the file, the field and the position for any malformed entry.
PLOTS_API CraftCookbook load_craft_cookbook(const std::string& path);
PLOTS_API CraftCookbook parse_craft_cookbook(const std::string& json_text, const std::string& source);

// Everything that changes while the agent acts.
struct PLOTS_API CraftState {
  std::array<CraftKind, kCraftCells> cells{};  // row-major: cells[y * 10 + x]
  int x = 0;                                   // column, 0 = left
  int y = 0;                                   // row, 0 = top; `down` increases y
  Action facing = kCraftDown;                  // kCraftDown .. kCraftRight
  std::vector<std::int32_t> inventory;         // one count per CraftCookbook::items()

  CraftKind at(int column, int row) const { return cells[static_cast<std::size_t>(row * kCraftGridSize + column)]; }
  CraftKind& at(int column, int row) { return cells[static_cast<std::size_t>(row * kCraftGridSize + column)]; }
  bool operator==(const CraftState& other) const;
};

// A task file, loaded: the world it starts in and how an expert solves it.
struct PLOTS_API CraftTask {
  std::string name;         // the environment's registered name (the file's stem)
  std::string description;
  std::string source;       // the file, for messages
  std::shared_ptr<const CraftCookbook> cookbook;
  CraftState initial;
  // Used only to record the demonstration; no agent ever sees it. Each
  // block is a subtask label and the actions that do it.
  std::vector<ExpertBlock> expert;
  // The paper's Table 1 row for this task, when the file gives one.
  std::optional<PaperTableRow> paper_table1;

  // The expert's actions, block after block.
  std::vector<Action> expert_plan() const;
  // The sketch (the block labels) and the alignment (each block's first action).
  SketchAnnotation expert_structure() const;
};

// Reads a task file. Its optional "recipes" field names the recipes file
// relative to the task file's folder (default "../recipes.json"). Throws
// InputError naming the file, the field and the position, e.g. an unknown
// symbol in map row 3 column 5 or an unknown action in expert block 4.
PLOTS_API CraftTask load_craft_task(const std::string& path);
// Parses a task from JSON text with a given cookbook (a "recipes" field, if
// present, must be a string but is not followed). `name` is the
// environment's name; `source` names the text in errors.
PLOTS_API CraftTask parse_craft_task(const std::string& json_text, const std::string& source, const std::string& name,
                           std::shared_ptr<const CraftCookbook> cookbook);

class PLOTS_API CraftWorld final : public Environment {
 public:
  explicit CraftWorld(std::shared_ptr<const CraftTask> task);

  int num_actions() const override { return kCraftNumActions; }
  std::string action_name(Action action) const override;
  // 100 cell kinds, x, y, facing, then one count per item.
  std::size_t observation_size() const override;
  Observation reset() override;
  // The grid with one character per kind, the agent as v ^ < > (its facing),
  // then the agent's position and the inventory.
  std::string render() const override;
  bool supports_snapshots() const override { return true; }
  void save_state(std::vector<std::int64_t>& words) const override;
  void restore_state(const std::int64_t* words, std::size_t count) override;

  const CraftState& state() const { return state_; }
  const CraftTask& task() const { return *task_; }
  // The observation of the current state (what step() and reset() return).
  Observation observe() const;

 protected:
  void apply_into(Action action, Observation& next) override;

 private:
  void observe_into(Observation& observation) const;
  void use_faced_cell();
  bool passable(CraftKind kind) const;
  std::int32_t& count(CraftKind item);

  std::shared_ptr<const CraftTask> task_;
  CraftState state_;
};

// Records the task's demonstration from its expert plan: observations, the
// sketch and the alignment, labelled with the task's name.
PLOTS_API Demonstration record_craft_demonstration(const CraftTask& task);

// Registers one environment per *.json file in `tasks_directory` (sorted by
// file name; the name is the file's stem and the committed demo is
// data/demos/NAME.json). A task file that fails to load is still registered
// under its name, with a description that says so and a factory that throws
// its InputError, so one broken file does not take down every other tool.
PLOTS_API void register_craft_tasks(Registry& registry, const std::string& tasks_directory);

}  // namespace plots
