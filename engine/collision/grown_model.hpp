#pragma once
#include "engine/core/model.hpp"

namespace qs {

// The model with every shape, robot bodies and obstacles alike, grown by `by` (negative: shrunk):
// sphere and capsule radii (a capsule is its segment's Minkowski sum with a ball, so this is its
// exact offset) and box half extents (a box grown so contains its exact offset) change by `by`,
// clamped at zero. Nothing else changes, so configurations and levels mean the same in both.
[[nodiscard]] Model grown(const Model& model, double by);

}  // namespace qs
