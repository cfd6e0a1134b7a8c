#pragma once
// A start or goal in collision, reported like a compile error: at the file:line:column of its
// statement, with the source line, a caret, which body hits what, and help.
#include <string>
#include <string_view>

#include "engine/collision/collision.hpp"
#include "engine/core/model.hpp"

namespace qs::cli {

// `what` is "start" or "goal"; `context` (may be empty) is added after "in collision", e.g.
// "with alpha=2" for a bench sweep point. Returns the rendered diagnostic.
[[nodiscard]] std::string endpoint_collision(const Model& model, std::string_view what, const Contact& contact,
                                             std::string_view context = {});

}  // namespace qs::cli
