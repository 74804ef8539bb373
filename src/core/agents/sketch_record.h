// Private to PLOTS-Sketch (src/core/agents/): one hypothesis as the tracker
// stores it. The evidence rules (sketch_evidence.cpp) read and make records;
// the hypothesis set (sketch_hypotheses.cpp) owns them, ranks them and undoes
// their changes on backtracks.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "plots/agents/sketch_hypotheses.h"
#include "sketch_alignment.h"

namespace plots::detail {

enum class HypothesisStatus : std::uint8_t { active, frozen, dropped };

struct HypothesisRecord {
  std::vector<Span> assignment;  // M, indexed by label id
  std::vector<Gap> gaps;         // the open stretches before `start`
  std::uint64_t content_hash = 0;
  // The alignment: elements [0, element) exactly cover plan positions
  // [0, start), and element `element` starts at `start`.
  std::uint32_t element = 0;
  std::uint32_t start = 0;
  HypothesisStatus status = HypothesisStatus::active;
  std::uint32_t created_at = 0;
  std::uint32_t parent = kNone;
  mutable HorizonWalk walk;  // the horizon check's cache
  // The score and `explained`, valid while rank_epoch equals the tracker's
  // epoch; the suggestion and what goes with it, while cache_epoch does.
  mutable std::uint64_t rank_epoch = std::numeric_limits<std::uint64_t>::max();
  mutable std::uint64_t cache_epoch = std::numeric_limits<std::uint64_t>::max();
  mutable long long score = 0;
  // The plan actions before `start` that the hypothesis explains as repeats:
  // for each assigned label, its length times its instances among elements
  // [0, element) after the first. The beam's evidence (see ranks_before).
  mutable long long explained = 0;
  mutable std::optional<Action> suggestion;
  // How many plan actions the suggestion continues: for a guess, the
  // actions of the guessed element the plan already ends with; from an
  // assignment, the assigned length plus the actions done in it.
  mutable std::size_t support = 0;
  // False for a suggestion from an assignment that cannot cover the
  // demonstration exactly (see AlignmentFitter::covers_exactly).
  mutable bool covers = true;
  mutable SuggestionKind kind = SuggestionKind::none;
  // SketchEvidence::alternative's memory, by exact (1) or not (0): the
  // distinct actions of the guesses in the order they first come, as far
  // as the guesses have been run, and whether they have been run to the
  // end; valid while epoch equals cache_epoch. The first of them not
  // failed is the first guess not failed.
  struct Alternatives {
    std::uint64_t epoch = std::numeric_limits<std::uint64_t>::max();
    std::vector<Action> actions;
    bool complete = false;
  };
  mutable Alternatives alternatives[2];
};

}  // namespace plots::detail
