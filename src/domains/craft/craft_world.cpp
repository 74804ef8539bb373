// The Craft world's rules: the cookbook's bookkeeping and the transition.
#include <algorithm>
#include <sstream>

#include "detail/json_fields.h"
#include "plots/domains/craft.h"

namespace plots {

namespace {

constexpr std::array<int, 4> kStepX = {0, 0, -1, 1};  // down, up, left, right
constexpr std::array<int, 4> kStepY = {1, -1, 0, 0};
constexpr std::array<char, 4> kAgentGlyph = {'v', '^', '<', '>'};

bool reserved_symbol(char symbol) {
  return symbol == '.' || std::find(kAgentGlyph.begin(), kAgentGlyph.end(), symbol) != kAgentGlyph.end();
}

}  // namespace

std::optional<Action> craft_action_from_name(const std::string& name) {
  for (int a = 0; a < kCraftNumActions; ++a) {
    if (name == kCraftActionNames[static_cast<std::size_t>(a)]) return a;
  }
  return std::nullopt;
}

CraftKind CraftCookbook::add_kind(const std::string& name, char symbol, CraftKindClass kind_class,
                                  const std::string& where) {
  if (name.empty()) throw InputError(where + ": a kind needs a non-empty name");
  if (find_kind(name)) throw InputError(where + ": kind " + detail::quoted(name) + " is defined twice");
  if (reserved_symbol(symbol)) {
    throw InputError(where + ": symbol " + detail::quoted(std::string(1, symbol)) +
                     " is reserved ('.' is the empty cell, v ^ < > draw the agent)");
  }
  if (static_cast<unsigned char>(symbol) <= ' ' || static_cast<unsigned char>(symbol) > '~') {
    throw InputError(where + ": a symbol must be one printable, non-space ASCII character");
  }
  if (auto other = find_symbol(symbol)) {
    throw InputError(where + ": symbol " + detail::quoted(std::string(1, symbol)) + " is already used by kind " +
                     detail::quoted(kind(*other).name));
  }
  const CraftKind number = static_cast<CraftKind>(kinds_.size());
  kinds_.push_back(KindInfo{name, symbol, kind_class});
  const bool item = kind_class == CraftKindClass::primitive || kind_class == CraftKindClass::craftable;
  slots_.push_back(item ? static_cast<int>(items_.size()) : -1);
  if (item) items_.push_back(number);
  return number;
}

void CraftCookbook::add_recipe(CraftRecipe recipe) { recipes_.push_back(std::move(recipe)); }

std::optional<CraftKind> CraftCookbook::find_kind(const std::string& name) const {
  for (std::size_t k = 0; k < kinds_.size(); ++k) {
    if (kinds_[k].name == name) return static_cast<CraftKind>(k);
  }
  return std::nullopt;
}

std::optional<CraftKind> CraftCookbook::find_symbol(char symbol) const {
  for (std::size_t k = 0; k < kinds_.size(); ++k) {
    if (kinds_[k].symbol == symbol) return static_cast<CraftKind>(k);
  }
  return std::nullopt;
}

int CraftCookbook::inventory_slot(CraftKind kind) const {
  if (kind < 0 || static_cast<std::size_t>(kind) >= slots_.size()) return -1;
  return slots_[static_cast<std::size_t>(kind)];
}

bool CraftCookbook::is_workshop(CraftKind kind) const {
  return std::any_of(recipes_.begin(), recipes_.end(), [kind](const CraftRecipe& r) { return r.workshop == kind; });
}

bool CraftCookbook::is_grabbable(CraftKind kind) const { return inventory_slot(kind) >= 0; }

void CraftCookbook::finish(const std::string& where) {
  const auto boundary = find_kind("boundary");
  if (!boundary || kind(*boundary).kind_class != CraftKindClass::environment) {
    throw InputError(where + ": the environment kinds must include 'boundary', the wall of the outer ring");
  }
  boundary_ = boundary;
  for (const char* rule_kind : {"water", "stone"}) {
    if (auto k = find_kind(rule_kind); k && kind(*k).kind_class != CraftKindClass::environment) {
      throw InputError(where + ": " + detail::quoted(rule_kind) + " must be an environment kind (the rules treat it as terrain)");
    }
  }
  for (const char* rule_item : {"bridge", "axe", "raft"}) {
    if (auto k = find_kind(rule_item); k && inventory_slot(*k) < 0) {
      throw InputError(where + ": " + detail::quoted(rule_item) + " must be a primitive or craftable (the rules look for it in the inventory)");
    }
  }
}

bool CraftState::operator==(const CraftState& other) const {
  return cells == other.cells && x == other.x && y == other.y && facing == other.facing && inventory == other.inventory;
}

std::vector<Action> CraftTask::expert_plan() const {
  SketchAnnotation structure;
  return concatenate_blocks(expert, structure, source);
}

SketchAnnotation CraftTask::expert_structure() const {
  SketchAnnotation structure;
  concatenate_blocks(expert, structure, source);
  return structure;
}

CraftWorld::CraftWorld(std::shared_ptr<const CraftTask> task) : task_(std::move(task)) {
  if (!task_ || !task_->cookbook) throw Error("CraftWorld: no task or no cookbook given");
  state_ = task_->initial;
}

std::string CraftWorld::action_name(Action action) const {
  if (action < 0 || action >= kCraftNumActions) throw ActionOutOfRange("craft: no action " + std::to_string(action));
  return kCraftActionNames[static_cast<std::size_t>(action)];
}

std::size_t CraftWorld::observation_size() const { return kCraftCells + 3 + task_->cookbook->items().size(); }

Observation CraftWorld::reset() {
  state_ = task_->initial;
  return observe();
}

Observation CraftWorld::observe() const {
  Observation observation;
  observation.reserve(observation_size());
  observation.insert(observation.end(), state_.cells.begin(), state_.cells.end());
  observation.push_back(state_.x);
  observation.push_back(state_.y);
  observation.push_back(state_.facing);
  observation.insert(observation.end(), state_.inventory.begin(), state_.inventory.end());
  return observation;
}

std::int32_t& CraftWorld::count(CraftKind item) {
  return state_.inventory[static_cast<std::size_t>(task_->cookbook->inventory_slot(item))];
}

bool CraftWorld::passable(CraftKind kind) const {
  if (kind == kCraftEmpty) return true;
  // Our addition for the Island task: with a raft the agent sails onto water.
  const CraftCookbook& cookbook = *task_->cookbook;
  const auto water = cookbook.water();
  const auto raft = cookbook.raft();
  return water && raft && kind == *water &&
         state_.inventory[static_cast<std::size_t>(cookbook.inventory_slot(*raft))] > 0;
}

Observation CraftWorld::apply(Action action) {
  if (action == kCraftUse) {
    use_faced_cell();
  } else {
    state_.facing = action;
    const int x = state_.x + kStepX[static_cast<std::size_t>(action)];
    const int y = state_.y + kStepY[static_cast<std::size_t>(action)];
    // The boundary ring keeps (x, y) inside the grid: it is never passable.
    if (passable(state_.at(x, y))) {
      state_.x = x;
      state_.y = y;
    }
  }
  return observe();
}

void CraftWorld::use_faced_cell() {
  const CraftCookbook& cookbook = *task_->cookbook;
  const int x = state_.x + kStepX[static_cast<std::size_t>(state_.facing)];
  const int y = state_.y + kStepY[static_cast<std::size_t>(state_.facing)];
  CraftKind& target = state_.at(x, y);
  if (target == kCraftEmpty) return;

  if (cookbook.is_grabbable(target)) {
    ++count(target);
    target = kCraftEmpty;
    return;
  }
  if (cookbook.is_workshop(target)) {
    // In file order, against the inventory as it stands after the recipes
    // before: that is how the original world crafts, and it keeps the
    // outcome independent of anything but the file.
    for (const CraftRecipe& recipe : cookbook.recipes()) {
      if (recipe.workshop != target) continue;
      const bool have_all = std::all_of(recipe.ingredients.begin(), recipe.ingredients.end(),
                                        [&](const auto& ingredient) { return count(ingredient.first) >= ingredient.second; });
      if (!have_all) continue;
      for (const auto& [item, needed] : recipe.ingredients) count(item) -= needed;
      ++count(recipe.output);
    }
    return;
  }
  if (const auto water = cookbook.water(); water && target == *water) {
    if (const auto bridge = cookbook.bridge(); bridge && count(*bridge) > 0) {
      --count(*bridge);
      target = kCraftEmpty;
    }
    return;
  }
  if (const auto stone = cookbook.stone(); stone && target == *stone) {
    if (const auto axe = cookbook.axe(); axe && count(*axe) > 0) target = kCraftEmpty;
    return;
  }
}

std::string CraftWorld::render() const {
  const CraftCookbook& cookbook = *task_->cookbook;
  std::ostringstream text;
  for (int y = 0; y < kCraftGridSize; ++y) {
    for (int x = 0; x < kCraftGridSize; ++x) {
      if (x == state_.x && y == state_.y) {
        text << kAgentGlyph[static_cast<std::size_t>(state_.facing)];
      } else {
        text << cookbook.kind(state_.at(x, y)).symbol;
      }
    }
    text << '\n';
  }
  text << "agent at x " << state_.x << ", y " << state_.y << ", facing "
       << kCraftActionNames[static_cast<std::size_t>(state_.facing)];
  if (state_.at(state_.x, state_.y) != kCraftEmpty) text << ", on " << cookbook.kind(state_.at(state_.x, state_.y)).name;
  text << "\ninventory:";
  bool any = false;
  for (std::size_t slot = 0; slot < cookbook.items().size(); ++slot) {
    if (state_.inventory[slot] == 0) continue;
    text << (any ? ", " : " ") << cookbook.kind(cookbook.items()[slot]).name << ' ' << state_.inventory[slot];
    any = true;
  }
  if (!any) text << " empty";
  text << '\n';
  return text.str();
}

Demonstration record_craft_demonstration(const CraftTask& task) {
  auto shared = std::make_shared<const CraftTask>(task);
  CraftWorld world(shared);
  return record_demonstration(task.name, world, task.expert);
}

}  // namespace plots
