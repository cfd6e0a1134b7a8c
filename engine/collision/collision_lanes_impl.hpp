// The lane path's body (see collision_lanes.hpp), included once per instruction set by
// collision_lanes_{sse2,avx2,avx512}.cpp with QS_LANES (lanes per register), QS_LANES_ENTRY and
// QS_LANES_ALL_ENTRY (the entry points' names) defined. Everything lives in an anonymous
// namespace: each of those translation units keeps its own copy, built for its own instruction
// set, and shares no code.
//
// Each function mirrors a scalar one (named in its comment) operation by operation, in the same
// order and with the same constants, so that every lane holds the bits the scalar path computes
// for that configuration: the verdicts are equal by construction, not by tolerance.
//
// Its parts, in the order they build on each other (engine/collision/lanes/):
//   vector.inl      the vectors, the per-instruction-set primitives (one group each), lane masks
//   kinematics.inl  link frames and placed bodies in the lanes
//   narrow.inl      exact obstacle and self-pair tests, back to the scalar ones where undecided
//   broad.inl       reach balls, box tests and each obstacle mode's candidates
//   blocks.inl      W configurations through the chain, and the every-verdict sieve
#include <cmath>
#include <cstring>
#include <type_traits>

#include "engine/collision/collision_lanes.hpp"

#if defined(__SSE2__)
#include <immintrin.h>
#endif

namespace qs::lanes {
namespace {

#include "engine/collision/lanes/vector.inl"
#include "engine/collision/lanes/kinematics.inl"
#include "engine/collision/lanes/narrow.inl"
#include "engine/collision/lanes/broad.inl"
#include "engine/collision/lanes/blocks.inl"

}  // namespace

std::int64_t QS_LANES_ENTRY(const Model& m, const Query& q) {
    for (std::size_t c0 = 0; c0 < q.count; c0 += W) {
        const Bits h = (q.planar ? block2<false>(m, q, c0) : block3<false>(m, q, c0)).hit;
        if (h) return static_cast<std::int64_t>(c0) + __builtin_ctz(h);
    }
    return -1;
}

std::size_t QS_LANES_ALL_ENTRY(const Model& m, const Query& q, std::uint8_t* in_collision) {
    if (q.base != kNone && m.ball && m.obstacle_count > 0 && q.pair_begin == q.pair_end && q.count <= UINT32_MAX)
        return all_sieved(m, q, in_collision);
    std::size_t hits = 0;
    for (std::size_t c0 = 0; c0 < q.count; c0 += W) {
        const Bits h = (q.planar ? block2<true>(m, q, c0) : block3<true>(m, q, c0)).hit;
        const std::size_t n = q.count - c0 < static_cast<std::size_t>(W) ? q.count - c0 : W;
        for (std::size_t l = 0; l < n; ++l) in_collision[c0 + l] = static_cast<std::uint8_t>(h >> l & 1u);
        hits += static_cast<std::size_t>(__builtin_popcount(h));  // lanes past the batch are never hit
    }
    return hits;
}

}  // namespace qs::lanes
