#pragma once
// The nearest index's bounds (nearest.hpp): the metric's lower bound over a kd node's box, the
// limit a box or node must beat, and the float boxes' outward rounding. Internal to the index.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "engine/core/space.hpp"

// The lower bound of the metric over a kd node's bounding box (in storage coordinates).
//
// Each coordinate k gets an offset: how far the query must move along k to enter the box's
// interval [lo, hi] along k. A block's bound combines its offsets, the total is the weighted sum
// of the blocks' bounds, exactly as qs::distance combines blocks.
//   Linear: offset = distance from q_k to [lo, hi]; block bound sqrt(sum offset^2) is at most
//     the Euclidean distance to any point of the box.
//   Wrapped: the box holds an arc of the circle covering the points' angles (wrapped into
//     [-pi, pi)); lo > hi marks an arc across the seam (from lo up through pi to hi), which keeps
//     boxes tight for points on both sides of +-pi. offset = the circle distance from the query
//     angle to that arc, at most |wrap_angle(p_k - q_k)| for every p in the box.
//   Quaternion (block distance acos|q.p|): for unit q, p, |q -+ p|^2 = 2 -+ 2 q.p, so with
//     c = min(|q - p|, |q + p|) we have |q.p| = 1 - c^2/2 and, since cos 2x = 1 - 2 sin^2 x,
//     acos|q.p| = 2 asin(c/2), increasing in c on [0, 2]. Over the box, |q - p| >= A with
//     A^2 = sum_k dist(q_k, [lo_k, hi_k])^2 and |q + p| = |-q - p| >= B likewise with -q, so
//     c >= min(A, B) and acos|q.p| >= 2 asin(min(A, B)/2). The Maclaurin series
//     2 asin(c/2) = c + c^3/24 + 3c^5/640 + ... has only non-negative terms for c in [0, 2], so
//     its partial sum g(c) = c + c^3/24 + 3c^5/640 is a lower bound as well, and cheap.
// Boxes are stored as floats rounded outward, so they only ever grow the true box.
//
// Leaf scans use the same idea per node: a squared lower bound of qs::distance (the key: sums of
// squares over all blocks, the chord |q -+ p| <= acos|q.p| for quaternions; floats on joint-only
// levels, see JointsFilter) is computed for every node of the leaf without branches, sqrt or
// acos; a node whose key is within the limit gets its distance computed with exactly
// qs::distance's operations in qs::distance's order, so the value is bit-identical to it (the
// build has no FMA contraction). The smallest key's node goes first, so that the limit it sets
// rejects nearly all the others.
//
// Rounding: the bounds are sums of non-negative terms, each computed to a few ulps, so they exceed
// their exact values by a relative 1e-15 at most. The chord bound sqrt(2 - 2|q.p|) is
// ill-conditioned at 0: an error e in |q.p| (a few ulps, more when stored quaternions are not
// exactly unit) moves it by up to sqrt(2e), while qs::distance's quat_angle is exact there. A box
// or node is therefore rejected only when its bound exceeds the best distance by a relative
// 1e-12 plus an absolute margin (Best::slack): 1e-9 (1 + extent), and 1e-5 per quaternion block,
// which covers quaternions whose norm is within 2.5e-11 of 1. The margin only makes pruning more
// conservative; the answer is always chosen by qs::distance's value.

namespace qs::nearest_detail {
// Internal linkage: each translation unit that includes this keeps its own copy, so that GCC
// inlines and specialises it as it would a file's own functions.
namespace {

constexpr double kTwoPi = 2 * kPi;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr float kInfF = std::numeric_limits<float>::infinity();
constexpr std::size_t kMaxStride = 256;  // Metric::block is 8 bits, so levels stay far below this

// Floats just below / above x, for boxes that must contain x.
inline float round_down(double x) {
    float f = static_cast<float>(x);
    if (static_cast<double>(f) > x) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
    return f;
}
inline float round_up(double x) {
    float f = static_cast<float>(x);
    if (static_cast<double>(f) < x) f = std::nextafter(f, std::numeric_limits<float>::infinity());
    return f;
}

// Distance from x to [lo, hi].
inline double gap(double x, double lo, double hi) { return std::max({lo - x, x - hi, 0.0}); }

// Circle distance from angle x in [-pi, pi) to the arc from lo forward to hi (across the seam
// when lo > hi).
inline double arc_offset(double x, double lo, double hi) {
    double w = hi - lo;
    if (w < 0) w += kTwoPi;
    if (w >= kTwoPi) return 0;
    double u = x - lo;
    if (u < 0) u += kTwoPi;
    else if (u >= kTwoPi) u -= kTwoPi;
    if (u <= w) return 0;
    return std::max(0.0, std::min(u - w, kTwoPi - u));
}

inline double chord_angle_bound(double c) {
    const double c2 = c * c;
    return c * (1 + c2 * (1.0 / 24 + c2 * (3.0 / 640)));
}

// wrap_angle (space.cpp) with its fast paths inlined; the same operations, so the same values.
inline double wrap_diff(double d) {
    if (d >= -kPi && d < kPi) return d;
    if (d >= kPi && d < 3 * kPi) return d - kTwoPi;
    if (d < -kPi && d >= -3 * kPi) return d + kTwoPi;
    return wrap_angle(d);
}

// The best node so far, and the limit beyond which a box or node cannot beat it (see the margin
// at the top).
struct Best {
    double d = kInf, limit = kInf, limit2 = kInf;
    std::int64_t id = -1;
    double slack;

    void offer(double dist, std::uint32_t node) {
        if (dist < d || (dist == d && node < id)) {
            d = dist;
            id = node;
            limit = d + d * 1e-12 + slack;
            limit2 = limit * limit;
        }
    }
};

}  // namespace
}  // namespace qs::nearest_detail
