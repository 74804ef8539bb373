// Which plots this is, for the provenance every result records.
#pragma once

#include <string>

#include "plots/export.h"

namespace plots {

// The release, e.g. "0.1.0".
PLOTS_API std::string version();

// The git commit the library was configured from, with "-modified" when the
// working tree had uncommitted changes, or "unknown" outside git.
PLOTS_API std::string git_commit();

}  // namespace plots
