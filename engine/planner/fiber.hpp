#pragma once
// Moving between the levels of a sequence (engine/core/model.hpp describes their storage layout).
// A smaller level is a quotient of a larger one: it keeps a prefix of the joints and either the
// same base or only the base position. The fiber X_k / X_{k-1} is what the smaller level leaves
// open: the base rotation when the smaller base is R2/R3, and the joints beyond its count.
#include <cstdint>

#include "engine/core/model.hpp"
#include "engine/core/rng.hpp"
#include "engine/core/space.hpp"

namespace qs {

// True when `small` is a quotient of `large` in the sense above (a strict one when `strict`).
[[nodiscard]] bool is_quotient(const Level& small, const Level& large, bool strict = true);

// out (small's stride) = the projection of q (large's stride).
void project(const Level& large, const Level& small, const double* q, double* out);

// Dimension of the fiber of `large` over `small`.
[[nodiscard]] std::uint16_t fiber_dimension(const Level& small, const Level& large);

// A uniform sample of the level's bounds: wrapped coordinates in [-pi, pi), SE(3) rotations
// uniform over the group.
void sample_uniform(const Metric& metric, Rng& rng, double* out);

// out (large's stride) = base_q (a configuration of `small`) composed with a uniform sample of
// the fiber. `large_metric` is metric_for(large).
void sample_fiber(const Level& small, const Level& large, const Metric& large_metric, const double* base_q,
                  Rng& rng, double* out);

}  // namespace qs
