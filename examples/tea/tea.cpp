// An example plots plugin: a tea-making procedure in a kitchen, written the
// way a user writes their own simulator — outside the plots tree, against
// the installed package, loaded by the tools with --plugin:
//
//   plots-run --plugin ./libtea.so --env tea --agent sketch
//   plots-bench --plugin ./libtea.so --envs tea --agents bps,sketch,nosketch --seeds 20
//   plots-run --plugin ./libtea.so --check --env tea
//
// The procedure: open the cupboard; three times: get a cup, boil the kettle,
// brew, sweeten, serve; close the cupboard (H = 83). A camera over the
// counter sees the cupboard, the kettle's water and light, steam, the cup,
// the tea's colour, the teabag's tag, whether the tea is stirred, and the
// cups served. It does not see the water's temperature until it steams, how
// long the tea has steeped between colour changes, or the sugar: the
// procedure is partially observed, and a step that adds sugar looks like one
// that does nothing. Only the cups served show whether the sugar was right.
#include <array>
#include <sstream>

#include <plots/plots.h>

namespace tea {

using plots::Action;
using plots::Observation;

enum TeaAction : Action {
  kOpenCupboard,
  kCloseCupboard,
  kTakeCup,
  kFillKettle,
  kSwitchKettle,
  kWait,
  kPourWater,
  kTeabag,
  kAddSugar,
  kStir,
  kServe,
  kActionCount
};

constexpr std::array<const char*, kActionCount> kActionNames = {
    "open_cupboard", "close_cupboard", "take_cup",  "fill_kettle", "switch_kettle", "wait",
    "pour_water",    "teabag",         "add_sugar", "stir",        "serve"};

constexpr int kCups = 3;
constexpr int kBoilingHeat = 11;   // waits until the kettle steams
constexpr int kDarkStrength = 4;   // the colour turns from light to dark
constexpr int kBrewedStrength = 6; // steeped long enough to serve
constexpr int kSugarSpoons = 2;

// The kitchen: nine state variables.
struct Kitchen {
  bool cupboard_open = false;
  int kettle = 0;  // 0 empty, 1 full, 2 full and switched on
  int heat = 0;    // hidden below kBoilingHeat
  int cup = 0;     // 0 no cup on the counter, 1 empty cup, 2 cup of water
  bool teabag_in = false;
  int strength = 0;  // how long the tea has steeped; seen only as a colour
  int sugar = 0;     // spoons; not seen at all
  bool stirred = false;
  int served = 0;
};

class TeaEnvironment final : public plots::Environment {
 public:
  int num_actions() const override { return kActionCount; }
  std::string action_name(Action action) const override {
    if (action < 0 || action >= kActionCount) throw plots::ActionOutOfRange("tea: no action " + std::to_string(action));
    return kActionNames[static_cast<std::size_t>(action)];
  }
  std::size_t observation_size() const override { return 8; }

  Observation reset() override {
    state_ = Kitchen{};
    return observe();
  }

  std::string render() const override {
    const Kitchen& k = state_;
    std::ostringstream text;
    text << "cupboard " << (k.cupboard_open ? "open" : "closed") << ", "
         << kCups - k.served - (k.cup ? 1 : 0) << " cups inside\n"
         << "kettle   " << (k.kettle == 0 ? "empty" : k.kettle == 1 ? "full, off" : "full, on") << ", heat " << k.heat
         << (k.heat >= kBoilingHeat ? " (steaming)" : "") << "\n"
         << "cup      " << (k.cup == 0 ? "none" : k.cup == 1 ? "empty" : "water") << (k.teabag_in ? " + teabag" : "")
         << ", strength " << k.strength << ", sugar " << k.sugar << (k.stirred ? ", stirred" : "") << "\n"
         << "served   " << k.served << " of " << kCups << "\n";
    return text.str();
  }

 protected:
  Observation apply(Action action) override {
    Kitchen& k = state_;
    // Time passes over the step: the kettle heats and the teabag steeps if
    // they were on and in when it began.
    if (k.kettle == 2 && k.heat < kBoilingHeat) ++k.heat;
    if (k.teabag_in && k.cup == 2) ++k.strength;
    switch (action) {
      case kOpenCupboard: k.cupboard_open = true; break;
      case kCloseCupboard: k.cupboard_open = false; break;
      case kTakeCup:
        if (k.cupboard_open && k.cup == 0 && k.served < kCups) k.cup = 1;
        break;
      case kFillKettle:
        if (k.kettle == 0) k.kettle = 1;
        break;
      case kSwitchKettle:
        if (k.kettle == 1) {
          k.kettle = 2;
        } else if (k.kettle == 2) {
          k.kettle = 1;
        }
        break;
      case kWait: break;
      case kPourWater:
        // Only boiling water is poured, and only into an empty cup.
        if (k.kettle == 1 && k.heat >= kBoilingHeat && k.cup == 1) {
          k.cup = 2;
          k.kettle = 0;
          k.heat = 0;
        }
        break;
      case kTeabag:
        if (k.cup == 2) k.teabag_in = !k.teabag_in;
        break;
      case kAddSugar:
        // Sugar goes into brewed tea, after the teabag is out.
        if (k.cup == 2 && !k.teabag_in && k.strength > 0) {
          ++k.sugar;
          k.stirred = false;
        }
        break;
      case kStir:
        if (k.cup == 2 && k.sugar > 0) k.stirred = true;
        break;
      case kServe:
        if (k.cup == 2 && !k.teabag_in && k.strength >= kBrewedStrength && k.sugar == kSugarSpoons && k.stirred) {
          ++k.served;
          k.cup = 0;
          k.strength = 0;
          k.sugar = 0;
          k.stirred = false;
        }
        break;
      default: break;
    }
    return observe();
  }

 private:
  // What the camera sees.
  Observation observe() const {
    const Kitchen& k = state_;
    const int colour = k.strength == 0 ? 0 : k.strength < kDarkStrength ? 1 : 2;
    return {k.cupboard_open ? 1 : 0, k.kettle, k.heat >= kBoilingHeat ? 1 : 0, k.cup, colour,
            k.teabag_in ? 1 : 0,     k.stirred ? 1 : 0, k.served};
  }

  Kitchen state_;
};

// The expert, in labelled blocks: the labels are the demo's sketch and the
// blocks' starts its alignment.
std::vector<plots::ExpertBlock> expert_blocks() {
  std::vector<Action> boil = {kFillKettle, kSwitchKettle};
  boil.insert(boil.end(), kBoilingHeat, kWait);
  boil.push_back(kSwitchKettle);
  std::vector<Action> brew = {kPourWater, kTeabag};
  brew.insert(brew.end(), kBrewedStrength - 1, kWait);
  brew.push_back(kTeabag);

  std::vector<plots::ExpertBlock> blocks = {{"open", {kOpenCupboard}}};
  for (int cup = 0; cup < kCups; ++cup) {
    blocks.push_back({"get_cup", {kTakeCup}});
    blocks.push_back({"boil", boil});
    blocks.push_back({"brew", brew});
    blocks.push_back({"sweeten", {kAddSugar, kAddSugar, kStir}});
    blocks.push_back({"serve", {kServe}});
  }
  blocks.push_back({"close", {kCloseCupboard}});
  return blocks;
}

void register_tea(plots::Registry& registry, const plots::PluginContext& context) {
  plots::EnvironmentEntry entry;
  entry.name = "tea";
  entry.description = "tea for three (example plugin): 11 actions, partially observed (heat, steeping, sugar), H = 83";
  entry.make = [] { return std::make_unique<TeaEnvironment>(); };
  // The demo lives beside the plugin, wherever it was installed.
  entry.demo_file = context.directory + "/tea.json";
  entry.record_demo = [] {
    TeaEnvironment kitchen;
    return plots::record_demonstration("tea", kitchen, expert_blocks());
  };
  registry.add(std::move(entry));
}

}  // namespace tea

PLOTS_PLUGIN(tea::register_tea)
