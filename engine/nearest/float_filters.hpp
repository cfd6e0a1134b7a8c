#pragma once
// The nearest index's float filters (nearest.hpp): where the leaves keep their nodes' coordinates
// as floats too (joint-only levels, SE(2) and SE(3) levels, none with wrapped joints), a leaf scan
// keys every slot with a float lower bound of its distance, a few slots at a time, and computes
// the exact distance (from the tree's doubles) only for the slots the key cannot reject. Each
// filter's comment proves that it never rejects a node nearer than the limit. Internal to the
// index.
#include <algorithm>
#include <cstring>
#include <limits>

#include "engine/nearest/exact_kernels.hpp"
#include "engine/nearest/nearest.hpp"

namespace qs::nearest_detail {
// Internal linkage: each translation unit that includes this keeps its own copy, so that GCC
// inlines and specialises it as it would a file's own functions.
namespace {

using v4f = float __attribute__((vector_size(16)));

// The query as floats, for either filter.
struct FloatQuery {
    bool usable = true;  // the query's floats are within the filters' range
    float qf[kMaxStride];
};

// Joint-only levels without wrapped joints (the arms): leaves also keep their coordinates as
// floats, SoA (stride rows of kBucket), and a leaf scan filters its slots by a float key computed
// four slots at a time, then computes qs::distance exactly (from the tree's doubles) only for the
// slots the filter cannot reject.
//
// Why the filter never rejects a node at distance <= limit. Let u = 2^-24, n the stride, p the
// node, q the query, p', q' their floats (round to nearest, |p| < 1e30, so |p - p'| <= u|p| + e
// with e = 2^-150 for subnormals), a = p' - q' (exact) and D = p - q. Then D = a + err with
// |err_k| <= u(|p_k| + |q_k|) + 2e, and |p| <= |q| + |D| (Euclidean norms), so
//   |D| (1 + u) >= |a| - 2u|q| - 2e sqrt(n).
// The float key sums fl(fl(p'_k - q'_k)^2) in order: a float difference is exact or has relative
// error u (subnormal differences are exact), each square adds u and at most e absolute, the sum
// (n - 1) u: key <= (1 + u)^(n+1) |a|^2 + 2ne. Hence |D| > limit whenever
//   key > T = (1 + u)^(n+1) (limit (1 + u) + 2u|q| + 2e sqrt(n))^2 + 2ne,
// which threshold() rounds up generously (a relative 1e-12, and 1e-40 for the e terms).
struct JointsFilter : FloatQuery {
    static constexpr float kFloatMax = std::numeric_limits<float>::max();
    double qnorm2_u;    // 2u|q|
    double growth;      // bounds (1 + u)^(n+1), with the margin
    double alone_k1, alone_k2, alone_g;  // see alone_threshold

    // slack: Best::slack, for alone_threshold.
    JointsFilter(const double* q, std::size_t n, double slack) {
        double s = 0;
        for (std::size_t k = 0; k < n; ++k) {
            s += q[k] * q[k];
            qf[k] = static_cast<float>(q[k]);
            usable = usable && std::fabs(q[k]) <= 1e30;
        }
        qnorm2_u = 2 * 0x1p-24 * std::sqrt(s) * (1 + 1e-12);
        growth = (1 + 1e-12) / (1 - static_cast<double>(n + 1) * 0x1p-24);
        const double q0 = qnorm2_u + 1e-40, up = (1 + 0x1p-23) * (1 + 3e-15), th = (1 + 0x1p-24) * (1 + 1e-15);
        alone_k1 = up * (1 + 1e-12) * th * (1 + 1e-15);
        alone_k2 = (q0 * up * (1 + 1e-12) * th + slack * th + q0) * (1 + 1e-15);
        alone_g = growth * (1 + 0x1p-22) * (1 + 1e-15);
    }
    // The threshold for the limit that a node whose key is `key` would set if it were the
    // nearest, without its exact distance. An upper bound of that distance |D|: each rounding of
    // the key loses at most a relative u (a subnormal square an absolute e), so
    // key >= (1 - u)^(n+1) |a|^2 - 2ne, and, as above with the signs turned,
    // |D| (1 - u) <= |a| + 2u|q| + 2e sqrt(n); growth bounds 1 / (1 - u)^(n+1), 1 + 2^-23 bounds
    // 1 / (1 - u). Then threshold(U + U 1e-12 + slack), the limit as Best::offer sets it, with the
    // chain's constants folded (alone_k1, alone_k2, alone_g, in the constructor), each rounded up
    // by a relative 1e-15 or more, which covers the rounding of the folded operations: fewer
    // dependent operations for the flat scan's lone-candidate test, which waits on them.
    [[nodiscard]] float alone_threshold(float key) const {
        const double a = std::sqrt(static_cast<double>(key) * growth + 1e-39);
        const double big = a * alone_k1 + alone_k2;
        const double t = big * big * alone_g + 1e-39;
        return t >= 0.5 * kFloatMax ? std::numeric_limits<float>::infinity() : static_cast<float>(t);
    }
    [[nodiscard]] float threshold(double limit) const {
        if (!(limit < 1e30)) return std::numeric_limits<float>::infinity();
        const double a = limit * (1 + 0x1p-24) * (1 + 1e-15) + qnorm2_u + 1e-40;
        const double t = a * a * growth + 1e-40;
        // Rounding t (1 + 2^-22) to the nearest float gives a float above t.
        return t >= 0.5 * kFloatMax ? std::numeric_limits<float>::infinity() : static_cast<float>(t * (1 + 0x1p-22));
    }
};

// qs::distance on a level of one weight-1 block of linear coordinates: its operations (0 + 1 x
// sqrt of the squares summed in order), so the same value.
inline double joints_distance(const double* q, const double* p, std::size_t n) {
    double sum = 0;
    for (std::size_t k = 0; k < n; ++k) {
        const double d = p[k] - q[k];
        sum += d * d;
    }
    return std::sqrt(sum);
}

// Calls f(i) for the slots i < count whose key is at most t, in increasing order, eight keys at a
// time (keys past the count are infinite, and the count bounds them when t is too); f may lower t.
template <class F>
inline void for_kept(const float* keys, std::uint32_t count, const float& t, const F& f) {
    for (std::uint32_t base = 0; base < count; base += 8) {
        const v4f tv = {t, t, t, t};
        v4f a, b;
        std::memcpy(&a, keys + base, sizeof a);
        std::memcpy(&b, keys + base + 4, sizeof b);
        const auto hit = (a <= tv) | (b <= tv);
        std::uint64_t h[2];
        std::memcpy(h, &hit, sizeof h);
        if ((h[0] | h[1]) == 0) continue;
        for (std::uint32_t i = base; i < std::min(base + 8, count); ++i)
            if (keys[i] <= t) f(i);
    }
}

// A float-filtered leaf's slots that its keys (m the smallest) cannot reject, offered: the slot of
// the smallest key first (it is nearly always the leaf's nearest, and the limit it sets rejects
// nearly all the others), then every other slot whose key is within the threshold, which
// threshold() recomputes as the limit falls.
template <class Threshold, class Offer>
inline void offer_kept(const float* keys, std::uint32_t count, float m, const Threshold& threshold, const Offer& offer) {
    float t = threshold();
    if (!(m <= t)) return;
    std::uint32_t arg = 0;
    while (keys[arg] != m) ++arg;
    offer(arg);
    t = threshold();
    for (std::uint32_t i = 0; i < count; ++i)
        if (keys[i] <= t && i != arg) {
            offer(i);
            t = threshold();
        }
}

// A float-filtered leaf's live slots that its keys cannot reject (vmin: the keys' minimum per
// lane), each offered with its exact distance dist(id); either filter's threshold.
template <class Filter, class Dist>
[[gnu::always_inline]] inline void offer_leaf(const float* keys, v4f vmin, const LeafView& v, const Filter& filter, Best& best,
                                              const Dist& dist) {
    const float m = std::min(std::min(vmin[0], vmin[1]), std::min(vmin[2], vmin[3]));
    offer_kept(keys, v.count, m, [&] { return filter.threshold(best.limit); }, [&](std::uint32_t i) {
        const std::uint32_t id = v.ids[i];
        if (!erased_in(v.erased, id)) best.offer(dist(id), id);
    });
}

// The kd-tree's leaves: the same keys as nearest_keys' kernel, but inline and with the stride
// fixed, eight slots at a time up to the leaf's count: inline, because a call to the out-of-line
// kernel per leaf costs more than a leaf's keys.
template <std::size_t N>
struct JointsFloat {
    using Exact = Kernel<0, 0, false, N>;
    Shape shape;
    const JointsFilter* filter;

    double box_bound(const float* lo, const float* hi, const double* q, const double* qx) const {
        return Exact::box_bound(shape, lo, hi, q, qx);
    }
    void leaf(const LeafView& v, const double* q, Best& best) const {
        const std::size_t n = Exact::stride(shape);
        alignas(16) float keys[NearestIndex::kBucket];
        v4f vmin = {kInfF, kInfF, kInfF, kInfF};
        using v4i = int __attribute__((vector_size(16)));
        const v4i lanes = {0, 1, 2, 3};
        const v4i count = {static_cast<int>(v.count), static_cast<int>(v.count), static_cast<int>(v.count),
                           static_cast<int>(v.count)};
        const v4f inf = {kInfF, kInfF, kInfF, kInfF};
        for (std::uint32_t base = 0; base < v.count; base += 8) {
            v4f acc[2] = {};
            for (std::size_t k = 0; k < n; ++k) {
                const float* row = v.coords + k * NearestIndex::kBucket + base;
                const float qk = filter->qf[k];
                const v4f qv = {qk, qk, qk, qk};
                for (int j = 0; j < 2; ++j) {
                    v4f x;
                    std::memcpy(&x, row + 4 * j, sizeof x);
                    const v4f d = x - qv;
                    acc[j] += d * d;
                }
            }
            for (int j = 0; j < 2; ++j) {
                const int at = static_cast<int>(base) + 4 * j;
                const v4i at4 = {at, at, at, at};
                const v4f key = lanes + at4 < count ? acc[j] : inf;  // slots past the count: never candidates
                std::memcpy(keys + at, &key, sizeof key);
                vmin = key < vmin ? key : vmin;
            }
        }
        offer_leaf(keys, vmin, v, *filter, best, [&](std::uint32_t id) {
            return Exact::distance(shape, q, v.points + static_cast<std::size_t>(id) * n, kInf, kInf);
        });
    }
};

// SE(2) and SE(3) levels (the snakes, the narrow passage) without wrapped joints: their leaves keep
// the float copy too, and a leaf scan keys each slot with a float lower bound of its distance,
//   key = |dp| + w_rot rot + |dj|,  rot = |wrap(d theta)| (SE(2)), sqrt(max(0, 2 - 2|q.p| - c)) (SE(3)),
// four slots at a time; only slots with key <= limit + E get the exact distance (doubles).
// Why nothing nearer is lost. sqrt(2 - 2x) <= acos(x) on [0, 1], so with exact arithmetic the key
// is at most the distance. In floats, with u = 2^-24 and M bounding every |coordinate| of the
// tree and the query (|quaternion components| <= 1 + u): each converted coordinate is off by at
// most uM, a difference by 2uM plus its own rounding, a block norm of m <= 256 differences by at
// most uM sqrt(m)(2m + 8) <= 2^14 uM in all; the SE(2) wrap (2 pi and the compare in floats) by
// under 20u, and the three-term sum by 2u of itself. For SE(3), |q.p| in floats is off by under
// 16u, so c = 2^-17 (> 40u) inside the square root keeps rot below sqrt(2 - 2|q.p|) whatever
// the rounding, and the square root's own rounding is a relative u. So key <= D (1 + 4u) + E0
// with E0 = 2^15 uM (1 + w_rot) + 64u, and the filter keeps every slot with D <= limit when
// E = E0 + 8u limit (PoseFilter, rounded up once more). E is 2^-9 M at most: the filter loses
// nearly nothing of its power on levels whose distances are of order 1.
struct PoseFilter : FloatQuery {
    double e0 = 0;
    PoseFilter(const double* q, std::size_t n, double tree_abs_max, double w_rot) {
        double m = tree_abs_max;
        for (std::size_t k = 0; k < n; ++k) {
            qf[k] = static_cast<float>(q[k]);
            m = std::max(m, std::fabs(q[k]));
            usable = usable && std::fabs(q[k]) <= 1e30;  // (false for a NaN, which max skips)
        }
        m = std::max(m, 1.0 + 0x1p-20);  // quaternion components
        e0 = (0x1p15 * 0x1p-24 * m * (1 + w_rot) + 64 * 0x1p-24) * (1 + 1e-12);
    }
    [[nodiscard]] float threshold(double limit) const {
        if (!(limit < 1e30)) return std::numeric_limits<float>::infinity();
        const double t = (limit * (1 + 8 * 0x1p-24) + e0) * (1 + 0x1p-22);
        return t >= 1e38 ? std::numeric_limits<float>::infinity() : static_cast<float>(t);
    }
};

template <int P, int R>
struct PoseFloat {
    using Exact = Kernel<P, R, false, 0>;
    Shape shape;
    const PoseFilter* filter;

    double box_bound(const float* lo, const float* hi, const double* q, const double* qx) const {
        return Exact::box_bound(shape, lo, hi, q, qx);
    }
    void leaf(const LeafView& v, const double* q, Best& best) const {
        const std::size_t n = shape.stride;
        alignas(16) float keys[NearestIndex::kBucket];
        const v4f zero = {0, 0, 0, 0}, inf = {kInfF, kInfF, kInfF, kInfF};
        const float w = static_cast<float>(shape.w_rot);
        const auto splat = [](float x) { return v4f{x, x, x, x}; };
        const auto row = [&](std::size_t k, std::uint32_t base) {
            v4f x;
            std::memcpy(&x, v.coords + k * NearestIndex::kBucket + base, sizeof x);
            return x;
        };
        const auto vsqrt = [](v4f x) {
            return v4f{__builtin_sqrtf(x[0]), __builtin_sqrtf(x[1]), __builtin_sqrtf(x[2]), __builtin_sqrtf(x[3])};
        };
        v4f vmin = inf;
        for (std::uint32_t base = 0; base < v.count; base += 4) {
            v4f sp = zero, sj = zero;
            for (std::size_t k = 0; k < static_cast<std::size_t>(P); ++k) {
                const v4f d = row(k, base) - splat(filter->qf[k]);
                sp += d * d;
            }
            v4f rot;
            if constexpr (R == 1) {
                const v4f d = row(P, base) - splat(filter->qf[P]);
                const v4f a = d < zero ? -d : d;
                const v4f other = splat(static_cast<float>(kTwoPi)) - a;
                rot = other < a ? other : a;
            } else {
                v4f dot = zero;
                for (std::size_t k = P; k < static_cast<std::size_t>(P) + 4; ++k) dot += row(k, base) * splat(filter->qf[k]);
                const v4f ad = dot < zero ? -dot : dot;
                v4f a = splat(2.0f) - splat(2.0f) * ad - splat(0x1p-17f);
                a = a < zero ? zero : a;
                rot = vsqrt(a);
            }
            for (std::size_t k = shape.joints_begin; k < n; ++k) {
                const v4f d = row(k, base) - splat(filter->qf[k]);
                sj += d * d;
            }
            v4f key = vsqrt(sp) + splat(w) * rot + vsqrt(sj);
            for (int i = 0; i < 4; ++i)
                if (base + static_cast<std::uint32_t>(i) >= v.count) key[i] = kInfF;  // past the count
            std::memcpy(keys + base, &key, sizeof key);
            vmin = key < vmin ? key : vmin;
        }
        offer_leaf(keys, vmin, v, *filter, best, [&](std::uint32_t id) {
            return Exact::distance(shape, q, v.points + static_cast<std::size_t>(id) * n, best.limit, best.limit2);
        });
    }
};

}  // namespace
}  // namespace qs::nearest_detail
