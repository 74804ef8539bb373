// The Piano domain: the music the expert plan plays, the hand geometry, the
// aliasing that makes the domain partially observable, and what that
// aliasing costs BPS and the oracle, computed exactly from the tree of hand
// states and checked against the agents.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include "plots/agents/oracle.h"
#include "plots/data_files.h"
#include "plots/domains/piano.h"
#include "support/test_support.h"

using namespace plots;

namespace {

constexpr std::size_t kHorizon = 64;

std::string heard(const std::vector<Observation>& observations) {
  std::string text;
  for (std::size_t t = 1; t < observations.size(); ++t) text += (t > 1 ? " " : "") + piano_note_name(observations[t][0]);
  return text;
}

std::string half_bar(const std::string& figure) { return "- - " + figure + " " + figure; }

// The hand after `plan` from reset.
PianoEnvironment after(const std::vector<Action>& plan) {
  PianoEnvironment environment;
  rollout(environment, plan);
  return environment;
}

// The mean and second moment of a number of failed tries.
struct Moments {
  double mean = 0;
  double second = 0;
  double sd() const { return std::sqrt(std::max(0.0, second - mean * mean)); }
};

// The tree plan search walks on the committed demo: its nodes are the hand
// states reached by prefixes that reproduce the demo so far. Tests may step
// environments (agents may not); this one does so exhaustively, from copies.
class HandTree {
 public:
  explicit HandTree(Demonstration demo) : demo_(std::move(demo)) {}

  const Demonstration& demo() const { return demo_; }

  // The environment after `action` from `environment`, and whether it
  // reproduced the demonstrated observation of step t.
  std::pair<PianoEnvironment, bool> try_action(const PianoEnvironment& environment, std::size_t t,
                                               Action action) const {
    PianoEnvironment next = environment;
    const bool matched = next.step(action) == demo_.observations[t + 1];
    return {next, matched};
  }

  // The most further demonstrated steps some continuation reproduces from
  // this hand at step t (kHorizon - t: the hand can finish the piece).
  std::size_t longest_reproduction(const PianoEnvironment& environment, std::size_t t) {
    if (t == kHorizon) return 0;
    const auto key = node(environment, t);
    if (auto it = longest_.find(key); it != longest_.end()) return it->second;
    std::size_t best = 0;
    for (Action a = 0; a < kPianoNumActions; ++a) {
      auto [next, matched] = try_action(environment, t, a);
      if (matched) best = std::max(best, 1 + longest_reproduction(next, t + 1));
    }
    return longest_[key] = best;
  }

  // The action sequences from this hand at step t that reproduce the rest
  // of the demonstration.
  double plans(const PianoEnvironment& environment, std::size_t t) {
    if (t == kHorizon) return 1;
    const auto key = node(environment, t);
    if (auto it = plans_.find(key); it != plans_.end()) return it->second;
    double count = 0;
    for (Action a = 0; a < kPianoNumActions; ++a) {
      auto [next, matched] = try_action(environment, t, a);
      if (matched) count += plans(next, t + 1);
    }
    return plans_[key] = count;
  }

  bool alive(const PianoEnvironment& environment, std::size_t t) {
    return longest_reproduction(environment, t) == kHorizon - t;
  }

  // Failed tries plan search spends below a dead node: every action after
  // every reproducing prefix in it is tried, in whatever order.
  double dead_cost(const PianoEnvironment& environment, std::size_t t) {
    const auto key = node(environment, t);
    if (auto it = dead_.find(key); it != dead_.end()) return it->second;
    double cost = 0;
    for (Action a = 0; a < kPianoNumActions; ++a) {
      auto [next, matched] = try_action(environment, t, a);
      cost += matched ? dead_cost(next, t + 1) : 1.0;
    }
    return dead_[key] = cost;
  }

  // The failed tries of plan search from a live node until the plan is
  // complete: the strategy's suggestions first (deterministic for the
  // oracle; none for BPS), then uniformly among untried actions. A bad try
  // costs 1 or its dead subtree; the bad tries before the first live child
  // in a random order and which live child comes first are independent,
  // so the moments add up child by child.
  Moments failures(const PianoEnvironment& environment, std::vector<Action>& plan, ExplorationStrategy* strategy) {
    const std::size_t t = plan.size();
    if (t == kHorizon) return {};
    if (!strategy) {
      if (auto it = bps_.find(node(environment, t)); it != bps_.end()) return it->second;
    }
    std::vector<double> cost(kPianoNumActions, 0.0);  // of a bad try
    std::vector<bool> live(kPianoNumActions, false);
    std::vector<PianoEnvironment> child;
    for (Action a = 0; a < kPianoNumActions; ++a) {
      auto [next, matched] = try_action(environment, t, a);
      live[a] = matched && alive(next, t + 1);
      cost[a] = !matched ? 1.0 : live[a] ? 0.0 : dead_cost(next, t + 1);
      child.push_back(next);
    }
    auto below = [&](Action a) {
      plan.push_back(a);
      const Moments m = failures(child[a], plan, strategy);
      plan.pop_back();
      return m;
    };

    std::vector<bool> failed(kPianoNumActions, false);
    double spent = 0;  // on suggestions that failed, in their fixed order
    Rng unused = make_rng(0, 0);
    Moments result;
    bool placed = false;
    while (strategy && !placed) {
      const std::optional<Action> suggestion = strategy->suggest(plan, failed, unused);
      if (!suggestion || failed[*suggestion]) break;
      if (live[*suggestion]) {
        result = below(*suggestion);
        placed = true;
      } else {
        spent += cost[*suggestion];
        failed[*suggestion] = true;
      }
    }
    if (!placed) {
      double bad_sum = 0, bad_squares = 0;
      std::vector<Action> live_children;
      for (Action a = 0; a < kPianoNumActions; ++a) {
        if (failed[a]) continue;
        if (live[a]) {
          live_children.push_back(a);
        } else {
          bad_sum += cost[a];
          bad_squares += cost[a] * cost[a];
        }
      }
      REQUIRE(!live_children.empty());
      // A bad try precedes the first of g live ones with probability
      // 1/(g+1); two bad tries both precede it with 2/((g+1)(g+2)).
      const double g = static_cast<double>(live_children.size());
      const double bad_mean = bad_sum / (g + 1);
      const double bad_second = bad_squares / (g + 1) + (bad_sum * bad_sum - bad_squares) * 2 / ((g + 1) * (g + 2));
      Moments next;
      for (Action a : live_children) {
        const Moments m = below(a);
        next.mean += m.mean / g;
        next.second += m.second / g;
      }
      result = {bad_mean + next.mean, bad_second + 2 * bad_mean * next.mean + next.second};
    }
    result = {spent + result.mean, spent * spent + 2 * spent * result.mean + result.second};
    if (!strategy) bps_[node(environment, t)] = result;
    return result;
  }

 private:
  using Node = std::tuple<int, int, std::size_t>;
  static Node node(const PianoEnvironment& environment, std::size_t t) {
    return {environment.hand().thumb_rest, environment.hand().thumb_offset, t};
  }

  Demonstration demo_;
  std::map<Node, std::size_t> longest_;
  std::map<Node, double> plans_;
  std::map<Node, double> dead_;
  std::map<Node, Moments> bps_;
};

// The mean episodes of `agent` over seeds 1..seeds, each run learned and replayed.
double mean_episodes(const std::string& agent, int seeds) {
  const Demonstration demo = Registry::builtin().default_demo("piano");
  double total = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    const LearnResult result = testing::learn_registered("piano", agent, static_cast<std::uint64_t>(seed));
    REQUIRE(result.learned());
    PianoEnvironment environment;
    CHECK(rollout(environment, result.plan) == demo.observations);
    total += static_cast<double>(result.episodes);
  }
  return total / seeds;
}

}  // namespace

TEST_CASE("Piano: the expert plan plays mm. 1-4 of the Prelude in C in sixteenths, as committed") {
  const Demonstration demo = Registry::builtin().default_demo("piano");
  PianoEnvironment environment;
  const std::vector<Action> plan = piano_expert_plan();
  REQUIRE(plan.size() == kHorizon);
  const std::vector<Observation> observations = rollout(environment, plan);
  CHECK(observations == demo.observations);
  CHECK(observations.front() == Observation{kPianoSilence});

  // Each half bar: two sixteenths of left hand (the right hand silent), then
  // the right hand's figure twice. C, Dm7/C, G7/B, C.
  const std::string c = half_bar("G4 C5 E5");
  const std::string dm7 = half_bar("A4 D5 F5");
  const std::string g7 = half_bar("G4 D5 F5");
  CHECK(heard(observations) == c + " " + c + " " + dm7 + " " + dm7 + " " + g7 + " " + g7 + " " + c + " " + c);
}

TEST_CASE("Piano: the committed demo is, byte for byte, what the expert plan records") {
  // What `plots-demos` checks: regenerating data/demos/piano.json changes nothing.
  CHECK(demonstration_to_json(record_piano_demonstration()) == read_text_file(data_path("demos/piano.json")));
}

TEST_CASE("Piano: the sketch has L = 24 over 5 subtasks, and a label stands for the same actions every time") {
  const Demonstration demo = Registry::builtin().default_demo("piano");
  REQUIRE(demo.sketch());
  REQUIRE(demo.alignment());
  const SketchAnnotation structure = piano_structure();
  CHECK(*demo.sketch() == *structure.sketch);
  CHECK(*demo.alignment() == *structure.alignment);
  const auto& sketch = *demo.sketch();
  const auto& alignment = *demo.alignment();
  CHECK(sketch.size() == 24);

  const std::vector<Action> plan = piano_expert_plan();
  std::map<std::string, std::vector<Action>> actions_of;
  for (std::size_t j = 0; j < sketch.size(); ++j) {
    const std::size_t end = j + 1 < sketch.size() ? alignment[j + 1] : plan.size();
    const std::vector<Action> actions(plan.begin() + static_cast<std::ptrdiff_t>(alignment[j]),
                                      plan.begin() + static_cast<std::ptrdiff_t>(end));
    auto [it, fresh] = actions_of.try_emplace(sketch[j], actions);
    if (!fresh) CHECK(actions == it->second);
    // Every half bar opens with its rest: (rest, figure, figure).
    CHECK((j % 3 == 0) == (sketch[j].rfind("rest_", 0) == 0));
  }
  CHECK(actions_of == std::map<std::string, std::vector<Action>>{
                          {"rest_thumb_to_g4", {kPianoThumbDown, kPianoThumbDown}},
                          {"rest_thumb_to_a4", {kPianoThumbDown, kPianoThumbUp}},
                          {"figure_c", {kPianoPressThumb, kPianoPressIndex, kPianoPressRing}},
                          {"figure_dm7", {kPianoPressThumb, kPianoPressMiddle, kPianoPressLittle}},
                          {"figure_g7", {kPianoPressThumb, kPianoPressMiddle, kPianoPressLittle}},
                      });
  // The rests recur inside the repeated structure: the learner that knows
  // one knows them all.
  CHECK(std::count(sketch.begin(), sketch.end(), "rest_thumb_to_g4") == 6);
  CHECK(std::count(sketch.begin(), sketch.end(), "rest_thumb_to_a4") == 2);
}

TEST_CASE("Piano: the hand geometry and the rest gestures") {
  CHECK(white_key_midi(0) == 21);   // A0
  CHECK(white_key_midi(23) == 60);  // C4
  CHECK(white_key_midi(51) == 108); // C8
  CHECK(piano_note_name(60) == "C4");
  CHECK(piano_note_name(kPianoSilence) == "-");

  PianoEnvironment environment;
  environment.reset();
  // Fingers 2-5 over C5 D5 E5 F5, the thumb in the middle of its range, on A4.
  std::string chord;
  for (Action press = kPianoPressThumb; press <= kPianoPressLittle; ++press) {
    PianoEnvironment copy = environment;
    chord += piano_note_name(copy.step(press)[0]) + " ";
  }
  CHECK(chord == "A4 C5 D5 E5 F5 ");

  // The thumb has three places (the paper's "max range of 3"): B4, A4, G4.
  // Past them a thumb move changes nothing and, like every move, is silent.
  const std::int32_t g4 = 67, a4 = 69, b4 = 71;  // MIDI
  CHECK(rollout(environment, {kPianoThumbDown, kPianoThumbDown, kPianoThumbDown, kPianoPressThumb}).back()[0] == g4);
  CHECK(environment.hand().thumb_offset == PianoHand::kMinThumbOffset);
  CHECK(rollout(environment, {kPianoThumbUp, kPianoThumbUp, kPianoPressThumb}).back()[0] == b4);
  CHECK(environment.hand().thumb_offset == 0);
  for (Action move = kPianoWristUp; move <= kPianoThumbUp; ++move) {
    CHECK(rollout(environment, {move}).back() == Observation{kPianoSilence});
  }
  // At the top of the keyboard the wrist goes no further.
  std::vector<Action> climb(60, kPianoWristUp);
  climb.push_back(kPianoPressLittle);
  CHECK(rollout(environment, climb).back()[0] == 108);

  // The two rest gestures put the thumb on G4 or A4 from either place.
  for (const std::vector<Action>& from : {std::vector<Action>{}, std::vector<Action>{kPianoThumbDown}}) {
    std::vector<Action> to_g4 = from, to_a4 = from;
    to_g4.insert(to_g4.end(), {kPianoThumbDown, kPianoThumbDown, kPianoPressThumb});
    to_a4.insert(to_a4.end(), {kPianoThumbDown, kPianoThumbUp, kPianoPressThumb});
    CHECK(rollout(environment, to_g4).back()[0] == g4);
    CHECK(rollout(environment, to_a4).back()[0] == a4);
  }
}

TEST_CASE("Piano: two hand states sound the same for two figures, then one of them cannot play on") {
  // After the first half bar the demonstrator rests with thumb_down twice
  // (the thumb already at full stretch: the hand stays, thumb on G4, fingers
  // over C5-F5) and plays G4 C5 E5 with fingers 1-2-4. Resting with
  // wrist_down, thumb_up instead moves the fingers to B4-E5 and leaves the
  // thumb on G4, where fingers 1-3-5 play the same G4 C5 E5. Nothing the
  // learner hears tells the two hands apart through the half bar, the next
  // rest and the A4 D5 that open m. 2, ten steps in all; then no finger of
  // the second hand, after any rest, reaches F5.
  HandTree tree(Registry::builtin().default_demo("piano"));
  const std::vector<Action> expert = piano_expert_plan();
  const std::vector<Action> first_half_bar(expert.begin(), expert.begin() + 8);
  std::vector<Action> demonstrated = first_half_bar, aliased = first_half_bar;
  demonstrated.insert(demonstrated.end(), {kPianoThumbDown, kPianoThumbDown});
  aliased.insert(aliased.end(), {kPianoWristDown, kPianoThumbUp});
  const PianoEnvironment demonstrator = after(demonstrated);
  const PianoEnvironment learner = after(aliased);
  CHECK(demonstrator.hand() != learner.hand());

  const std::vector<Action> figure_135 = {kPianoPressThumb, kPianoPressMiddle, kPianoPressLittle};
  std::vector<Action> played = aliased;
  for (int i = 0; i < 2; ++i) played.insert(played.end(), figure_135.begin(), figure_135.end());
  PianoEnvironment replay;
  CHECK(rollout(replay, played) == std::vector<Observation>(tree.demo().observations.begin(),
                                                            tree.demo().observations.begin() + 17));

  CHECK(tree.longest_reproduction(demonstrator, 10) == kHorizon - 10);
  CHECK(tree.longest_reproduction(learner, 10) == 10);
  REQUIRE(piano_note_name(tree.demo().observations[21][0]) == "F5");  // step 20: where it is exposed

  // That is the deepest a wrong rest goes: at every one of the eight rests,
  // each of the 16 silent gestures either leaves a hand that can finish the
  // piece or is exposed within those ten steps; most fail at the next note.
  std::size_t deepest = 0;
  for (std::size_t rest = 0; rest < kHorizon; rest += 8) {
    const std::vector<Action> prefix(expert.begin(), expert.begin() + static_cast<std::ptrdiff_t>(rest));
    for (Action first = kPianoWristUp; first <= kPianoThumbUp; ++first) {
      for (Action second = kPianoWristUp; second <= kPianoThumbUp; ++second) {
        std::vector<Action> gesture = prefix;
        gesture.insert(gesture.end(), {first, second});
        const std::size_t reach = tree.longest_reproduction(after(gesture), rest + 2);
        if (reach < kHorizon - rest - 2) deepest = std::max(deepest, reach);
      }
    }
  }
  CHECK(deepest == 10);

  // Many hands can play the piece: 16,128 plans reproduce it. A learner
  // whose table is keyed by the action history must tell all their
  // prefixes apart.
  CHECK(tree.plans(PianoEnvironment(), 0) == 16128);
}

TEST_CASE("Piano: BPS needs the episodes the hand tree implies, backtracking out of wrong rests") {
  // The exact distribution of BPS's failed tries on this tree (HandTree::
  // failures): mean 529.8, so 530.8 episodes (the final one succeeds), sd
  // 156.5. Of the mean, each of the 48 presses costs (k-1)/2 = 4 (on a live
  // path exactly one finger plays the note: 192); the 16 rest steps, with
  // the wrong gestures' subtrees searched to exhaustion, the other 338.
  // Over 100 seeds the mean has standard error sd/10; we allow 4 of them.
  HandTree tree(Registry::builtin().default_demo("piano"));
  std::vector<Action> plan;
  const Moments theory = tree.failures(PianoEnvironment(), plan, nullptr);
  CHECK(1 + theory.mean == Approx(530.79).margin(0.01));
  const int seeds = 100;
  CHECK(std::abs(mean_episodes("bps", seeds) - (1 + theory.mean)) < 4 * theory.sd() / std::sqrt(seeds));

  int backtracking_runs = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    backtracking_runs += testing::learn_registered("piano", "bps", seed).backtracks > 0;
  }
  // A run without backtracking must, at the very first rest, take
  // thumb_down as its first silent action at both steps (each 1 in 4):
  // P(no backtrack) <= 1/16, so ten of ten seeds backtracking is the likely
  // case (we saw it); we ask for nine.
  CHECK(backtracking_runs >= 9);
}

TEST_CASE("Piano: the oracle needs the episodes the hand tree implies") {
  // The oracle's suggestions are deterministic given the plan, so its
  // failed tries have an exact distribution too (HandTree::failures with
  // the oracle strategy): 193.9 episodes, sd 66.5. It pays BPS's rate in the
  // first instances (the first half bar: 80 for the rest from the start,
  // 12 for figure_c; m. 2's first half bar: 46 + 12; figure_g7: 12) and a
  // little where the rest gesture it learned first (e.g. wrist_up,
  // thumb_down, fine in m. 2) fails when replayed from another hand.
  const Demonstration demo = Registry::builtin().default_demo("piano");
  HandTree tree(demo);
  OracleAlignment oracle;
  Task task;
  task.num_actions = kPianoNumActions;
  task.horizon = kHorizon;
  task.structure.sketch = demo.sketch();
  task.structure.alignment = demo.alignment();
  oracle.start(task);
  std::vector<Action> plan;
  const Moments theory = tree.failures(PianoEnvironment(), plan, &oracle);
  const int seeds = 100;
  CHECK(1 + theory.mean == Approx(193.92).margin(0.01));
  CHECK(std::abs(mean_episodes("oracle", seeds) - (1 + theory.mean)) < 4 * theory.sd() / std::sqrt(seeds));
}

TEST_CASE("Piano: the rendering shows the notes heard and the hand on the keyboard") {
  PianoEnvironment environment;
  rollout(environment, {kPianoThumbDown, kPianoThumbDown, kPianoPressThumb, kPianoPressIndex, kPianoPressRing,
                        kPianoThumbDown, kPianoThumbUp, kPianoPressThumb});
  const std::string picture = environment.render();
  CHECK(picture.find("  - - G4 C5 E5\n  - - A4\n") != std::string::npos);
  CHECK(picture.find("keys: F4   G4   A4   B4   C5   D5   E5   F5   G5   A5") != std::string::npos);
  CHECK(picture.find("hand:  .    .    1    .    2    3    4    5    .    .") != std::string::npos);
}
