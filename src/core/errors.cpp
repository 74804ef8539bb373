#include "plots/errors.h"

#include "detail/json_fields.h"

namespace plots {

std::string quoted(const std::string& text) { return detail::quoted(text); }

}  // namespace plots
