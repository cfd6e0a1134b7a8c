#pragma once
// What the planner asks of a collision checker (engine/planner/qrrt.hpp, motion.hpp, path.hpp).
// NativeChecker, FclChecker and CertifiedChecker (engine/collision/) satisfy it, as do the tests'
// own checkers; the planner is a template over it, so there is no virtual call per query.
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <span>

namespace qs {

// first_collision(level, configs): `configs` holds configurations of Model::levels[level] back to
// back (that level's stride each); returns the index of the first one in collision, or -1 when
// all are free, and may stop at the first hit. checks(): configurations decided so far, a count
// that only grows. The verdict for a configuration depends on the configuration alone, not on
// the batch it came in.
template <class C>
concept CollisionChecker = requires(C& checker, const C& const_checker, std::size_t level,
                                    std::span<const double> configs) {
    { checker.first_collision(level, configs) } -> std::same_as<std::int64_t>;
    { const_checker.checks() } -> std::same_as<std::uint64_t>;
};

}  // namespace qs
