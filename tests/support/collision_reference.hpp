#pragma once
// An all-pairs reference for the native checker's tests: every body of a level against every
// obstacle and every self pair of the level, with the narrow phase's exact tests and no broad
// phase, reach test or planar path.
#include <cstddef>

#include "engine/core/model.hpp"

namespace qs::reference {

// Whether configuration q of the level collides (all bodies, all obstacles, all pairs).
[[nodiscard]] bool brute_force_collides(const Model& m, std::size_t level, const double* q);

}  // namespace qs::reference
