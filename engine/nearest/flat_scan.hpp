#pragma once
// The nearest index's flat scan (nearest.hpp): while a joint-only tree is small, one scan of a
// flat float copy of every node (the key kernel of nearest_keys.hpp) instead of the kd-tree walk.
// Included by search.cpp alone.
#include "engine/nearest/float_filters.hpp"

namespace qs::nearest_detail {
// Internal linkage: each translation unit that includes this keeps its own copy, so that GCC
// inlines and specialises it as it would a file's own functions.
namespace {

// A small tree: every node's key from the flat copy (ids 0 to count - 1), no kd-tree walk; then
// the exact distances of the nodes the filter cannot reject. (Not inlined: its key buffer would
// enlarge the frame of every query.)
[[gnu::noinline]] inline std::int64_t scan_flat(nearest_keys::Fn keys_fn, const JointsFilter& filter, const float* flat,
                                         std::uint32_t count, std::size_t n, const double* points,
                                         const std::uint64_t* erased, const double* q, double slack) {
    alignas(32) float keys[NearestIndex::kFlatMax];
    std::uint32_t arg = 0;
    const float m = keys_fn(flat, count, n, filter.qf, keys, &arg);
    keys[arg] = kInfF;  // arg is offered first, the others below
    if (!erased_in(erased, arg)) {
        // arg is the answer, without its exact distance, when no other key is within the
        // threshold of an upper bound of that distance (see JointsFilter::alone_threshold).
        bool alone = true;
        for_kept(keys, count, filter.alone_threshold(m), [&](std::uint32_t) { alone = false; });
        if (alone) return arg;
    }
    Best best;
    best.slack = slack;
    const auto offer = [&](std::uint32_t id) {
        if (!erased_in(erased, id)) best.offer(joints_distance(q, points + static_cast<std::size_t>(id) * n, n), id);
    };
    // The smallest key first: its node is nearly always the nearest, and the limit it sets
    // rejects nearly all the others.
    offer(arg);
    float t = filter.threshold(best.limit);
    for_kept(keys, count, t, [&](std::uint32_t i) {
        offer(i);
        t = filter.threshold(best.limit);
    });
    return best.id;
}

}  // namespace
}  // namespace qs::nearest_detail
