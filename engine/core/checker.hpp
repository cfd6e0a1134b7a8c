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

namespace qs {

// What certification (engine/planner/certify.hpp) asks of a clearance query: bound(level, q,
// cap_body, body_out, cap_pair, pair_out) writes for each body i of level `level` at
// configuration q a value body_out[i] <= min(cap_body[i], the distance from body i to the nearest
// obstacle), and for each self-collision pair p of the level pair_out[p] <= min(cap_pair[p], the
// distance between its bodies): lower bounds, never above the true distances. prepare(level, a,
// reach, pair_reach) comes first for each edge from a: until the next prepare, bound() is only
// asked about that edge's states, and only needs to be exact for what comes within reach[i] of
// body i (pair_reach[p] for pair p) at a. NativeClearance (engine/collision/clearance.hpp)
// satisfies it.
template <class C>
concept ClearanceBounds = requires(C& c, std::size_t level, const double* q, std::span<const double> cap,
                                   std::span<double> out) {
    { c.prepare(level, q, cap, cap) } -> std::same_as<void>;
    { c.bound(level, q, cap, out, cap, out) } -> std::same_as<void>;
};

}  // namespace qs
