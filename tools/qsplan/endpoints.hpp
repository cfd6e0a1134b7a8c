#pragma once
// A start or goal in collision, reported like a compile error: at the file:line:column of its
// statement, with the source line, a caret, which body hits what, and help.
#include <optional>
#include <string>
#include <vector>
#include <string_view>

#include "engine/collision/clearance.hpp"
#include "engine/collision/collision.hpp"
#include "engine/core/model.hpp"

namespace qs::cli {

// `what` is "start" or "goal"; `context` (may be empty) is added after "in collision", e.g.
// "with alpha=2" for a bench sweep point. Returns the rendered diagnostic.
[[nodiscard]] std::string endpoint_collision(const Model& model, std::string_view what, const Contact& contact,
                                             std::string_view context = {});

// The start or goal free but nearer to something than certified planning needs (the problem's
// clearance plus the certificate's floor, engine/planner/certify.hpp): no edge from it could be
// proven. Returns the rendered diagnostic, or nothing when the state is clear enough.
[[nodiscard]] std::optional<std::string> endpoint_too_close(const Model& model, NativeClearance& clearance,
                                                            std::string_view what, const std::vector<double>& q,
                                                            double required);

}  // namespace qs::cli
