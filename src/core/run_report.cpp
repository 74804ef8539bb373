#include "plots/run_report.h"

namespace plots {

std::string describe(Outcome outcome) {
  switch (outcome) {
    case Outcome::learned: return "learned";
    case Outcome::budget_exhausted: return "not learned within budget";
    case Outcome::no_plan_exists: return "no plan reproduces this demonstration";
    case Outcome::gave_up: return "not learned: the agent gave up";
    case Outcome::stopped: return "stopped before it was learned";
    case Outcome::memory_limit: return "stopped: the memory limit was reached";
  }
  return "unknown";
}

std::string outcome_id(Outcome outcome) {
  switch (outcome) {
    case Outcome::learned: return "learned";
    case Outcome::budget_exhausted: return "budget_exhausted";
    case Outcome::no_plan_exists: return "no_plan_exists";
    case Outcome::gave_up: return "gave_up";
    case Outcome::stopped: return "stopped";
    case Outcome::memory_limit: return "memory_limit";
  }
  return "unknown";
}

}  // namespace plots
