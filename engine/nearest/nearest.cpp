#include "engine/nearest/nearest.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstring>
#include <limits>
#include <utility>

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
// exactly unit) moves it by up to sqrt(2e), while qs::distance's quat_angle is exact there. A box or node is therefore rejected only when its bound exceeds the
// best distance by a relative 1e-12 plus an absolute margin: 1e-9 (1 + extent), and 1e-5 per
// quaternion block, which covers quaternions whose norm is within 2.5e-11 of 1. The margin only
// makes pruning more conservative; the answer is always chosen by qs::distance's value.

namespace qs {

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

// Two lanes of doubles, GCC's vector extension: SSE2 in the default build. Loads go through
// memcpy, so no alignment is assumed.
using v2d = double __attribute__((vector_size(16)));
inline v2d splat(double x) { return v2d{x, x}; }
inline v2d load2(const double* p) {
    v2d v;
    std::memcpy(&v, p, sizeof v);
    return v;
}

// What the specialised kernels need of the metric.
struct Shape {
    std::size_t stride;
    std::size_t joints_begin;  // the joint block: [joints_begin, stride), weight 1
    bool has_joints;
    double w_rot;              // the rotation block's weight
    const std::uint8_t* wrapped;
};

// A level metric_for builds: P position coordinates (a weight-1 block, none when P = 0), a
// rotation block (R = 1: one wrapped angle, R = 2: a quaternion, R = 0: none) and a weight-1
// joint block (W: with wrapped coordinates).
// N: the stride when known at compile time (0: read from the shape), so that the common strides
// get their coordinate loops unrolled and the query held in registers.
template <int P, int R, bool W, std::size_t N>
struct Kernel {
    static constexpr std::size_t kRot = P;
    static std::size_t stride(const Shape& s) { return N != 0 ? N : s.stride; }

    // Lower bound of the distance from q (qx: wrapped angles in [-pi, pi)) to the box.
    static double box_bound(const Shape& s, const float* lo, const float* hi, const double* q, const double* qx) {
        if constexpr (P == 0 && R == 0 && !W) {
            // One block of linear coordinates: its squared gaps summed two at a time.
            v2d acc = splat(0.0);
            std::size_t k = 0;
            for (; k + 2 <= stride(s); k += 2) {
                const v2d x = load2(q + k);
                const v2d l = {lo[k], lo[k + 1]}, h = {hi[k], hi[k + 1]};
                v2d o = l - x;
                const v2d o2 = x - h;
                o = o > o2 ? o : o2;
                o = o > splat(0.0) ? o : splat(0.0);
                acc += o * o;
            }
            double g = acc[0] + acc[1];
            if (k < stride(s)) {
                const double o = gap(q[k], lo[k], hi[k]);
                g += o * o;
            }
            return std::sqrt(g);
        }
        double total = 0;
        if constexpr (P > 0) {
            double g = 0;
            for (std::size_t k = 0; k < P; ++k) {
                const double o = gap(q[k], lo[k], hi[k]);
                g += o * o;
            }
            total = std::sqrt(g);
        }
        if constexpr (R == 1) {
            total += s.w_rot * arc_offset(qx[kRot], lo[kRot], hi[kRot]);
        } else if constexpr (R == 2) {
            double a = 0, b = 0;
            for (std::size_t k = kRot; k < kRot + 4; ++k) {
                const double o = gap(q[k], lo[k], hi[k]), om = gap(-q[k], lo[k], hi[k]);
                a += o * o;
                b += om * om;
            }
            total += s.w_rot * chord_angle_bound(std::sqrt(std::min(a, b)));
        }
        double g = 0;
        for (std::size_t k = s.joints_begin; k < stride(s); ++k) {
            const double o = W && s.wrapped[k] ? arc_offset(qx[k], lo[k], hi[k]) : gap(q[k], lo[k], hi[k]);
            g += o * o;
        }
        return total + std::sqrt(g);
    }

    // qs::distance(q, p), or infinity once a lower bound of it exceeds limit (limit2 = limit^2).
    static double distance(const Shape& s, const double* q, const double* p, double limit, double limit2) {
        double sp = 0;
        for (std::size_t k = 0; k < P; ++k) {
            const double d = p[k] - q[k];
            sp += d * d;
        }
        if (P > 0 && sp > limit2) return kInf;
        double rot = 0, rot_lb = 0;
        if constexpr (R == 1) {
            const double d = wrap_diff(p[kRot] - q[kRot]);
            rot = d * d;
            rot_lb = s.w_rot * std::fabs(d);
        } else if constexpr (R == 2) {
            rot = std::fabs(q[kRot] * p[kRot] + q[kRot + 1] * p[kRot + 1] + q[kRot + 2] * p[kRot + 2] +
                            q[kRot + 3] * p[kRot + 3]);
            rot_lb = s.w_rot * std::sqrt(std::max(0.0, 2 - 2 * rot));
        }
        const double rest = limit - rot_lb;
        if (!(rest >= 0)) return kInf;
        const double rest2 = rest * rest;
        double sj = 0;
        std::size_t k = s.joints_begin;
        for (; k + 4 <= stride(s); k += 4) {
            for (std::size_t i = k; i < k + 4; ++i) {
                double d = p[i] - q[i];
                if (W && s.wrapped[i]) d = wrap_diff(d);
                sj += d * d;
            }
            if (sp + sj > rest2) return kInf;
        }
        for (; k < stride(s); ++k) {
            double d = p[k] - q[k];
            if (W && s.wrapped[k]) d = wrap_diff(d);
            sj += d * d;
        }
        if (sp + sj > rest2) return kInf;
        // qs::distance's sum: the blocks in order, each weight times its value.
        double total = 0;
        if constexpr (P > 0) total = std::sqrt(sp);
        if constexpr (R == 1) total += s.w_rot * std::sqrt(rot);
        if constexpr (R == 2) total += s.w_rot * quat_angle(q + kRot, p + kRot);
        if (s.has_joints) total += std::sqrt(sj);
        return total;
    }
};

// Any other metric: per-block loops over the coordinates' kinds.
struct GenericKernel {
    const Metric* m;
    const std::uint32_t* block_begin;
    const std::uint32_t* block_end;
    std::size_t blocks;

    double box_bound(const float* lo, const float* hi, const double* q, const double* qx) const {
        double total = 0;
        for (std::size_t b = 0; b < blocks; ++b) {
            double sa = 0, sb = 0;
            for (std::size_t k = block_begin[b]; k < block_end[b]; ++k) {
                double o;
                switch (m->kind[k]) {
                    case CoordKind::Wrapped: o = arc_offset(qx[k], lo[k], hi[k]); break;
                    case CoordKind::Quat: {
                        const double om = gap(-q[k], lo[k], hi[k]);
                        sb += om * om;
                        o = gap(q[k], lo[k], hi[k]);
                        break;
                    }
                    default: o = gap(q[k], lo[k], hi[k]); break;
                }
                sa += o * o;
            }
            total += m->block_weight[b] *
                     (m->block_is_quat[b] ? chord_angle_bound(std::sqrt(std::min(sa, sb))) : std::sqrt(sa));
        }
        return total;
    }

    double distance(const double* q, const double* p, double limit) const {
        double total = 0;
        for (std::size_t b = 0; b < blocks; ++b) {
            std::size_t i = block_begin[b];
            const double w = m->block_weight[b];
            if (m->block_is_quat[b]) {
                const double d = std::fabs(q[i] * p[i] + q[i + 1] * p[i + 1] + q[i + 2] * p[i + 2] + q[i + 3] * p[i + 3]);
                total += w * std::sqrt(std::max(0.0, 2 - 2 * d));
            } else {
                double sum = 0;
                for (; i < block_end[b]; ++i) {
                    const double d = m->kind[i] == CoordKind::Wrapped ? wrap_diff(p[i] - q[i]) : p[i] - q[i];
                    sum += d * d;
                }
                total += w * std::sqrt(sum);
            }
            if (total > limit) return kInf;
        }
        return qs::distance(*m, q, p);
    }
};

}  // namespace

NearestIndex::NearestIndex(const Metric& metric, const std::vector<double>* points)
    : metric_(metric), points_(points), stride_(metric.stride()) {
    assert(points_ != nullptr);
    assert(stride_ > 0 && stride_ <= kMaxStride);
    const std::size_t blocks = metric_.block_weight.size();
    slack_abs_ = 1e-9 * (1 + metric_.extent);
    for (std::size_t b = 0; b < blocks; ++b)
        if (metric_.block_is_quat[b]) slack_abs_ += 1e-5 * metric_.block_weight[b];
    block_begin_.assign(blocks, 0);
    block_end_.assign(blocks, 0);
    for (std::size_t k = stride_; k-- > 0;) block_begin_[metric_.block[k]] = static_cast<std::uint32_t>(k);
    for (std::size_t k = 0; k < stride_; ++k) block_end_[metric_.block[k]] = static_cast<std::uint32_t>(k + 1);
    wrapped_.resize(stride_);
    for (std::size_t k = 0; k < stride_; ++k) wrapped_[k] = metric_.kind[k] == CoordKind::Wrapped ? 1 : 0;

    // Recognise the layouts metric_for builds: [position block] [rotation block] [joint block].
    const auto size_of = [&](std::size_t b) { return block_end_[b] - block_begin_[b]; };
    const auto plain = [&](std::size_t b) {  // a weight-1 block of linear coordinates
        if (metric_.block_is_quat[b] || metric_.block_weight[b] != 1.0) return false;
        for (std::size_t k = block_begin_[b]; k < block_end_[b]; ++k)
            if (metric_.kind[k] != CoordKind::Linear) return false;
        return true;
    };
    const auto joint_block = [&](std::size_t b) {
        if (metric_.block_is_quat[b] || metric_.block_weight[b] != 1.0) return false;
        for (std::size_t k = block_begin_[b]; k < block_end_[b]; ++k) joints_wrap_ = joints_wrap_ || wrapped_[k];
        joints_begin_ = block_begin_[b];
        return true;
    };
    bool contiguous = true;  // blocks are runs in order (metric_for always makes them so)
    for (std::size_t k = 1; k < stride_; ++k) contiguous = contiguous && metric_.block[k] >= metric_.block[k - 1];
    layout_ = Layout::Generic;
    joints_begin_ = static_cast<std::uint32_t>(stride_);
    if (contiguous && blocks >= 1) {
        const bool se2_rot = blocks >= 2 && !metric_.block_is_quat[1] && size_of(1) == 1 && wrapped_[block_begin_[1]];
        const bool se3_rot = blocks >= 2 && metric_.block_is_quat[1] && size_of(1) == 4;
        if (blocks == 1 && joint_block(0)) {
            layout_ = Layout::Joints;
        } else if (plain(0) && (size_of(0) == 2 || size_of(0) == 3) && (se2_rot || se3_rot) &&
                   (size_of(0) == 2) == se2_rot) {
            if (blocks == 2 || (blocks == 3 && joint_block(2))) layout_ = se2_rot ? Layout::SE2 : Layout::SE3;
        } else if (plain(0) && (size_of(0) == 2 || size_of(0) == 3)) {
            if (blocks == 1 || (blocks == 2 && joint_block(1))) layout_ = size_of(0) == 2 ? Layout::R2 : Layout::R3;
        }
        if (layout_ == Layout::Generic) joints_wrap_ = false;
    }
    flat_layout_ = layout_ == Layout::Joints && !joints_wrap_;
    float_layout_ = float_ok_ = flat_layout_ || ((layout_ == Layout::SE2 || layout_ == Layout::SE3) && !joints_wrap_);
    flat_live_ = flat_layout_;
    // AVX-512 has no key kernel of its own: 16 lanes would leave most of a small leaf's empty.
    const SimdIsa isa = default_simd();
    set_simd(isa == SimdIsa::Avx512 ? SimdIsa::Avx2 : isa);
}

bool NearestIndex::set_simd(SimdIsa isa) {
    static_assert(kBucket == nearest_keys::kChunk, "the key kernel reads buckets");
    switch (isa) {
        case SimdIsa::Scalar:
        case SimdIsa::Sse2:
            keys_ = nearest_keys::keys_sse2;
            isa_ = SimdIsa::Sse2;
            break;
#ifdef QS_WIDE_LANES
        case SimdIsa::Avx2:
            if (!simd_supported(SimdIsa::Avx2)) return false;
            keys_ = nearest_keys::keys_avx2;
            isa_ = isa;
            break;
#endif
        default: return false;
    }
    // Where the flat scan stopped beating the kd-tree (R^2 to R^8, uniform points and queries,
    // BENCHMARKS.md): with AVX2 about 450 ids at stride 2, 1500 at 5, 4500 at 8, as the kd-tree's
    // pruning weakens with the dimension; SSE2 scans at half the speed.
    const std::size_t per = isa_ == SimdIsa::Avx2 ? 64 : 16;
    const std::size_t reach = std::min<std::size_t>(kFlatMax, per * stride_ * stride_);
    flat_max_ = flat_layout_ ? static_cast<std::uint32_t>(reach) : 0;
    if (inserted_ > flat_max_) drop_flat();
    return true;
}

void NearestIndex::drop_flat() {
    flat_live_ = false;
    std::vector<float>().swap(flat_);  // (`flat_ = {}` would keep the capacity)
}

void NearestIndex::reserve(std::size_t nodes) {
    // Leaves average about 70% full and a binary tree has as many inner nodes as leaves.
    const std::size_t leaves = nodes * 10 / (7 * kBucket) + 1;
    nodes_.reserve(2 * leaves);
    boxes_.reserve(4 * leaves * stride_);
    bucket_ids_.reserve(leaves * kBucket);
    // (Not the flat copy: planners reserve for more nodes than most trees reach.)
    if (float_layout_) bucket_f_.reserve(leaves * kBucket * stride_);
    erased_bits_.reserve(nodes / 64 + 1);
}

void NearestIndex::clear() {
    nodes_.clear();
    boxes_.clear();
    bucket_ids_.clear();
    bucket_f_.clear();
    flat_.clear();
    flat_live_ = flat_layout_;
    float_ok_ = float_layout_;
    float_abs_max_ = 0;
    free_nodes_.clear();
    free_buckets_.clear();
    erased_bits_.clear();
    root_ = kNone;
    inserted_ = erased_ = 0;
}

std::size_t NearestIndex::memory_bytes() const {
    return sizeof(*this) + nodes_.capacity() * sizeof(Node) + boxes_.capacity() * sizeof(float) +
           (bucket_ids_.capacity() + free_nodes_.capacity() + free_buckets_.capacity() +
            scratch_ids_.capacity() + block_begin_.capacity() + block_end_.capacity()) * sizeof(std::uint32_t) +
           erased_bits_.capacity() * sizeof(std::uint64_t) + (bucket_f_.capacity() + flat_.capacity()) * sizeof(float) +
           wrapped_.capacity() + metric_.kind.capacity() + metric_.block.capacity() + metric_.block_is_quat.capacity() +
           (metric_.block_weight.capacity() + metric_.lower.capacity() + metric_.upper.capacity()) * sizeof(double);
}

double NearestIndex::coord(const double* pts, std::uint32_t id, std::size_t k) const {
    const double v = pts[static_cast<std::size_t>(id) * stride_ + k];
    return wrapped_[k] ? wrap_angle(v) : v;
}

std::uint32_t NearestIndex::new_node() {
    if (!free_nodes_.empty()) {
        const std::uint32_t n = free_nodes_.back();
        free_nodes_.pop_back();
        return n;
    }
    nodes_.emplace_back();
    boxes_.resize(boxes_.size() + 2 * stride_);
    return static_cast<std::uint32_t>(nodes_.size() - 1);
}

std::uint32_t NearestIndex::new_bucket() {
    if (!free_buckets_.empty()) {
        const std::uint32_t b = free_buckets_.back();
        free_buckets_.pop_back();
        return b;
    }
    bucket_ids_.resize(bucket_ids_.size() + kBucket);
    if (float_layout_) bucket_f_.resize(bucket_f_.size() + kBucket * stride_);
    return static_cast<std::uint32_t>(bucket_ids_.size() / kBucket - 1);
}

void NearestIndex::put(std::uint32_t bucket, std::uint32_t slot, std::uint32_t id) {
    bucket_ids_[static_cast<std::size_t>(bucket) * kBucket + slot] = id;
    if (float_layout_) put_floats(bucket_f_.data() + static_cast<std::size_t>(bucket) * kBucket * stride_ + slot, id);
}

void NearestIndex::put_floats(float* c, std::uint32_t id) {
    const double* p = points_->data() + static_cast<std::size_t>(id) * stride_;
    for (std::size_t k = 0; k < stride_; ++k) {
        // Beyond the float filter's range (see JointsFloat): queries take the double kernel.
        if (!(std::fabs(p[k]) <= 1e30)) {
            float_ok_ = false;
            c[k * kBucket] = 0;
        } else {
            c[k * kBucket] = static_cast<float>(p[k]);
            float_abs_max_ = std::max(float_abs_max_, std::fabs(p[k]));
        }
    }
}

// The box of a non-empty set of ids. A wrapped coordinate gets the shorter of [min, max] and the
// arc across the seam from the smallest non-negative angle to the largest negative one.
void NearestIndex::set_box(std::uint32_t node, const std::uint32_t* first, const std::uint32_t* last) {
    assert(first != last);
    const double* pts = points_->data();
    float* lo = box(node);
    float* hi = lo + stride_;
    for (std::size_t k = 0; k < stride_; ++k) {
        double mn = kInf, mx = -kInf, min_pos = kInf, max_neg = -kInf;
        for (const std::uint32_t* p = first; p != last; ++p) {
            const double v = coord(pts, *p, k);
            mn = std::min(mn, v);
            mx = std::max(mx, v);
            if (v >= 0) min_pos = std::min(min_pos, v);
            else max_neg = std::max(max_neg, v);
        }
        lo[k] = round_down(mn);
        hi[k] = round_up(mx);
        // The margin keeps lo > hi unambiguous after rounding.
        if (wrapped_[k] && min_pos < kInf && max_neg > -kInf && max_neg - min_pos + kTwoPi < mx - mn - 1e-4) {
            lo[k] = round_down(min_pos);
            hi[k] = round_up(max_neg);
        }
    }
}

void NearestIndex::grow_box(std::uint32_t node, std::uint32_t id) {
    const double* pts = points_->data();
    float* lo = box(node);
    float* hi = lo + stride_;
    for (std::size_t k = 0; k < stride_; ++k) {
        const double v = coord(pts, id, k);
        if (!wrapped_[k]) {
            if (v < lo[k]) lo[k] = round_down(v);
            if (v > hi[k]) hi[k] = round_up(v);
            continue;
        }
        const double l = lo[k], h = hi[k];
        if (l <= h ? (v >= l && v <= h) : (v >= l || v <= h)) continue;
        // Extend the arc the shorter way; close it when the gap left would be tiny, so that
        // rounding never makes the arc wrap past itself.
        double fwd = v - h, back = l - v;
        if (fwd < 0) fwd += kTwoPi;
        if (back < 0) back += kTwoPi;
        if (fwd + back < 1e-4) {
            lo[k] = round_down(-kPi);
            hi[k] = round_up(kPi);
        } else if (fwd <= back) {
            hi[k] = round_up(v);
        } else {
            lo[k] = round_down(v);
        }
    }
}

// A balanced subtree over [first, last): split at the median of the widest weighted coordinate
// of its box until buckets fit. Both halves of a split get at least kBucket / 2 ids. Ids equal to
// the split value may land on either side.
std::uint32_t NearestIndex::build(std::uint32_t* first, std::uint32_t* last) {
    const std::size_t n = static_cast<std::size_t>(last - first);
    const std::uint32_t idx = new_node();
    set_box(idx, first, last);
    if (n <= kBucket) {
        const std::uint32_t b = new_bucket();
        for (std::uint32_t i = 0; i < n; ++i) put(b, i, first[i]);
        Node& leaf = nodes_[idx];
        leaf = Node{};
        leaf.dim = kLeaf;
        leaf.child[0] = b;
        leaf.count = static_cast<std::uint32_t>(n);
        return idx;
    }
    const double* pts = points_->data();
    const float* lo = box(idx);
    const float* hi = lo + stride_;
    std::size_t best_k = 0;
    double best_spread = -1;
    for (std::size_t k = 0; k < stride_; ++k) {
        double w = static_cast<double>(hi[k]) - lo[k];
        if (w < 0) w += kTwoPi;  // an arc across the seam
        const double spread = w * metric_.block_weight[metric_.block[k]];
        if (spread > best_spread) {
            best_spread = spread;
            best_k = k;
        }
    }
    std::uint32_t* mid = first + n / 2;
    std::nth_element(first, mid, last, [&](std::uint32_t a, std::uint32_t b) {
        return coord(pts, a, best_k) < coord(pts, b, best_k);
    });
    {
        Node& node = nodes_[idx];
        node = Node{};
        node.split = coord(pts, *mid, best_k);
        node.dim = static_cast<std::uint16_t>(best_k);
        node.count = static_cast<std::uint32_t>(n);
    }
    const std::uint32_t left = build(first, mid);
    const std::uint32_t right = build(mid, last);
    nodes_[idx].child[0] = left;
    nodes_[idx].child[1] = right;
    return idx;
}

// Replaces the subtree at path[at] by a balanced one over its ids (plus `extra_id` if given).
void NearestIndex::rebuild(const std::uint32_t* path, std::size_t at, std::uint32_t extra_id) {
    const std::uint32_t sub = path[at];
    scratch_ids_.clear();
    std::array<std::uint32_t, kMaxDepth + 2> stack;
    std::size_t sp = 0;
    stack[sp++] = sub;
    while (sp > 0) {
        const std::uint32_t i = stack[--sp];
        const Node& n = nodes_[i];
        if (n.dim == kLeaf) {
            const auto begin = bucket_ids_.begin() + static_cast<std::ptrdiff_t>(n.child[0]) * kBucket;
            scratch_ids_.insert(scratch_ids_.end(), begin, begin + n.count);
            free_buckets_.push_back(n.child[0]);
        } else {
            assert(sp + 2 <= stack.size());
            stack[sp++] = n.child[0];
            stack[sp++] = n.child[1];
        }
        free_nodes_.push_back(i);
    }
    if (extra_id != kNone) scratch_ids_.push_back(extra_id);

    const std::uint32_t fresh = build(scratch_ids_.data(), scratch_ids_.data() + scratch_ids_.size());
    if (at == 0) {
        root_ = fresh;
    } else {
        Node& parent = nodes_[path[at - 1]];
        parent.child[parent.child[0] == sub ? 0 : 1] = fresh;
    }
}

void NearestIndex::insert(std::uint32_t id) {
    assert(id == inserted_);
    assert(points_->size() >= (static_cast<std::size_t>(id) + 1) * stride_);
    if (erased_bits_.size() * 64 <= id) erased_bits_.push_back(0);
    ++inserted_;
    if (flat_live_ && inserted_ > flat_max_) drop_flat();
    if (flat()) {
        if (id % kBucket == 0) flat_.resize(flat_.size() + kBucket * stride_);
        put_floats(flat_.data() + static_cast<std::size_t>(id / kBucket) * kBucket * stride_ + id % kBucket, id);
    }
    if (root_ == kNone) {
        std::array<std::uint32_t, 1> one = {id};
        root_ = build(one.data(), one.data() + 1);
        return;
    }

    const double* pts = points_->data();
    std::array<std::uint32_t, kMaxDepth + 1> path;
    std::size_t depth = 0;
    std::uint32_t node = root_;
    while (nodes_[node].dim != kLeaf) {
        assert(depth < kMaxDepth);
        path[depth++] = node;
        grow_box(node, id);
        Node& n = nodes_[node];
        ++n.count;
        const double x = coord(pts, id, n.dim);
        int side;
        if (x < n.split) side = 0;
        else if (x > n.split) side = 1;
        else side = nodes_[n.child[0]].count <= nodes_[n.child[1]].count ? 0 : 1;
        node = n.child[side];
    }
    path[depth] = node;
    Node& leaf = nodes_[node];
    if (leaf.count < kBucket) {
        put(leaf.child[0], leaf.count, id);
        ++leaf.count;
        grow_box(node, id);
    } else {
        rebuild(path.data(), depth, id);
    }

    // Scapegoat: rebuild the highest ancestor where one child holds more than 3/4 of the ids.
    // Small subtrees are exempt; their leaves hold at least kBucket / 2 ids each, which bounds
    // their depth, and rebuilding them would cost more than it saves.
    for (std::size_t i = 0; i < depth; ++i) {
        const Node& n = nodes_[path[i]];
        if (n.count < 4 * kBucket) break;
        const std::uint32_t heavy = std::max(nodes_[n.child[0]].count, nodes_[n.child[1]].count);
        if (4ull * heavy > 3ull * n.count) {
            rebuild(path.data(), i, kNone);
            break;
        }
    }
}

void NearestIndex::erase(std::uint32_t id) {
    assert(id < inserted_);
    std::uint64_t& word = erased_bits_[id >> 6];
    const std::uint64_t bit = std::uint64_t{1} << (id & 63);
    if (word & bit) return;
    word |= bit;
    ++erased_;
    // An infinite key: never the flat scan's smallest while a live node is left (see scan_flat).
    if (flat()) {
        float* c = flat_.data() + static_cast<std::size_t>(id / kBucket) * kBucket * stride_ + id % kBucket;
        for (std::size_t k = 0; k < stride_; ++k) c[k * kBucket] = kInfF;
    }
}

std::size_t NearestIndex::depth() const {
    if (root_ == kNone) return 0;
    std::array<std::pair<std::uint32_t, std::uint32_t>, 2 * kMaxDepth + 2> stack;
    std::size_t sp = 0, deepest = 0;
    stack[sp++] = {root_, 1};
    while (sp > 0) {
        const auto [i, d] = stack[--sp];
        deepest = std::max<std::size_t>(deepest, d);
        const Node& n = nodes_[i];
        if (n.dim == kLeaf) continue;
        assert(sp + 2 <= stack.size());
        stack[sp++] = {n.child[0], d + 1};
        stack[sp++] = {n.child[1], d + 1};
    }
    return deepest;
}

namespace {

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

// One leaf as search() hands it to a kernel.
struct LeafView {
    const std::uint32_t* ids;
    std::uint32_t count;
    const double* points;  // the tree's buffer, stride doubles per id
    const std::uint64_t* erased;
    const float* coords;   // the bucket's float copy (JointsFloat only)
};

inline bool erased_in(const std::uint64_t* bits, std::uint32_t id) { return (bits[id >> 6] >> (id & 63)) & 1; }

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
struct JointsFilter {
    using v4f = float __attribute__((vector_size(16)));
    static constexpr float kFloatMax = std::numeric_limits<float>::max();
    double qnorm2_u;    // 2u|q|
    double growth;      // bounds (1 + u)^(n+1), with the margin
    double alone_k1, alone_k2, alone_g;  // see alone_threshold
    bool usable = true;  // the query's floats are within the derivation's range
    float qf[kMaxStride];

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
    using v4f = JointsFilter::v4f;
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

// A small tree: every node's key from the flat copy (ids 0 to count - 1), no kd-tree walk; then
// the exact distances of the nodes the filter cannot reject. (Not inlined: its key buffer would
// enlarge the frame of every query.)
[[gnu::noinline]] std::int64_t scan_flat(nearest_keys::Fn keys_fn, const JointsFilter& filter, const float* flat,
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

// The kd-tree's leaves: the same keys as nearest_keys' kernel, but inline and with the stride
// fixed, eight slots at a time up to the leaf's count: inline, because a call to the out-of-line
// kernel per leaf costs more than a leaf's keys (BENCHMARKS.md, "Nearest neighbours").
template <std::size_t N>
struct JointsFloat {
    using Exact = Kernel<0, 0, false, N>;
    using v4f = JointsFilter::v4f;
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
        const float m = std::min(std::min(vmin[0], vmin[1]), std::min(vmin[2], vmin[3]));
        offer_kept(keys, v.count, m, [&] { return filter->threshold(best.limit); }, [&](std::uint32_t i) {
            const std::uint32_t id = v.ids[i];
            if (!erased_in(v.erased, id)) best.offer(Exact::distance(shape, q, v.points + static_cast<std::size_t>(id) * n, kInf, kInf), id);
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
struct PoseFilter {
    using v4f = float __attribute__((vector_size(16)));
    double e0 = 0;
    bool usable = true;  // the query's floats are within the derivation's range
    float qf[kMaxStride];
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
    using v4f = PoseFilter::v4f;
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
        const float m = std::min(std::min(vmin[0], vmin[1]), std::min(vmin[2], vmin[3]));
        offer_kept(keys, v.count, m, [&] { return filter->threshold(best.limit); }, [&](std::uint32_t i) {
            const std::uint32_t id = v.ids[i];
            if (!erased_in(v.erased, id))
                best.offer(Exact::distance(shape, q, v.points + static_cast<std::size_t>(id) * n, best.limit, best.limit2), id);
        });
    }
};

// A leaf's live nodes, each offered with its distance: dist(p) for p the node's stride doubles.
template <class Dist>
void scan_points(const LeafView& v, std::size_t stride, Best& best, const Dist& dist) {
    for (std::uint32_t i = 0; i < v.count; ++i) {
        const double* p = v.points + static_cast<std::size_t>(v.ids[i]) * stride;
        __builtin_prefetch(p);
        __builtin_prefetch(p + stride - 1);
    }
    for (std::uint32_t i = 0; i < v.count; ++i) {
        const std::uint32_t id = v.ids[i];
        if (!erased_in(v.erased, id)) best.offer(dist(v.points + static_cast<std::size_t>(id) * stride), id);
    }
}

// Adapters so that search() calls both kernel kinds alike.
template <class K>
struct Specialised {
    Shape shape;
    double box_bound(const float* lo, const float* hi, const double* q, const double* qx) const {
        return K::box_bound(shape, lo, hi, q, qx);
    }
    void leaf(const LeafView& v, const double* q, Best& best) const {
        scan_points(v, K::stride(shape), best,
                    [&](const double* p) { return K::distance(shape, q, p, best.limit, best.limit2); });
    }
};

struct Generic {
    GenericKernel k;
    std::size_t stride;
    double box_bound(const float* lo, const float* hi, const double* q, const double* qx) const {
        return k.box_bound(lo, hi, q, qx);
    }
    void leaf(const LeafView& v, const double* q, Best& best) const {
        scan_points(v, stride, best, [&](const double* p) { return k.distance(q, p, best.limit); });
    }
};

}  // namespace

// Depth first, the child with the smaller box bound first; a subtree is skipped when its box
// bound exceeds the best distance so far (plus the margin).
template <class K>
std::int64_t NearestIndex::search(const K& kernel, const double* q) const {
    const std::size_t n = stride_;
    std::array<double, kMaxStride> qx;
    for (std::size_t k = 0; k < n; ++k) qx[k] = wrapped_[k] ? wrap_angle(q[k]) : q[k];
    const float* boxes = boxes_.data();
    const auto bound_of = [&](std::uint32_t node) {
        const float* lo = boxes + static_cast<std::size_t>(node) * 2 * n;
        return kernel.box_bound(lo, lo + n, q, qx.data());
    };

    struct Pending {
        std::uint32_t node;
        double bound;
    };
    std::array<Pending, kMaxDepth + 1> stack;
    std::size_t sp = 0;
    Best best;
    best.slack = slack_abs_;
    std::uint32_t node = root_;
    for (;;) {
        bool pruned = false;
        while (nodes_[node].dim != kLeaf) {
            const Node& nd = nodes_[node];
            const double b0 = bound_of(nd.child[0]), b1 = bound_of(nd.child[1]);
            const int near = b0 <= b1 ? 0 : 1;
            const double bn = near == 0 ? b0 : b1, bf = near == 0 ? b1 : b0;
            if (bn > best.limit) {
                pruned = true;
                break;
            }
            if (bf <= best.limit) {
                assert(sp < stack.size());
                stack[sp++] = Pending{nd.child[1 - near], bf};
            }
            node = nd.child[near];
        }
        if (!pruned) {
            const Node& leaf = nodes_[node];
            const std::size_t b = leaf.child[0];
            kernel.leaf(LeafView{bucket_ids_.data() + b * kBucket, leaf.count, points_->data(), erased_bits_.data(),
                                 float_layout_ ? bucket_f_.data() + b * kBucket * n : nullptr},
                        q, best);
        }
        // Resume at the most recent far child that may still hold something nearer.
        for (;;) {
            if (sp == 0) return best.id;
            const Pending& e = stack[--sp];
            if (e.bound > best.limit) continue;
            node = e.node;
            break;
        }
    }
}

std::int64_t NearestIndex::nearest(const double* q) const {
    if (root_ == kNone || size() == 0) return -1;
    Shape s{stride_, joints_begin_, joints_begin_ < stride_, 0, wrapped_.data()};
    if (layout_ == Layout::SE2 || layout_ == Layout::SE3) s.w_rot = metric_.block_weight[1];
    // The kernel for the layout, with the stride fixed at compile time where it is one of these.
    std::int64_t found = -1;
    const auto run = [&]<int P, int R, bool W, std::size_t... Ns>(std::index_sequence<Ns...>) {
        const bool fixed = ((stride_ == Ns && (found = search(Specialised<Kernel<P, R, W, Ns>>{s}, q), true)) || ...);
        if (!fixed) found = search(Specialised<Kernel<P, R, W, 0>>{s}, q);
        return found;
    };
    using Strides = std::index_sequence<1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12>;  // joint-only levels
    using None = std::index_sequence<>;  // the others: the stride read at run time
    if (flat_layout_ && float_ok_) {
        const JointsFilter filter(q, stride_, slack_abs_);
        if (filter.usable && flat())
            return scan_flat(keys_, filter, flat_.data(), static_cast<std::uint32_t>(inserted_), stride_,
                             points_->data(), erased_bits_.data(), q, slack_abs_);
        const auto run_float = [&]<std::size_t... Ns>(std::index_sequence<Ns...>) {
            const bool fixed = ((stride_ == Ns && (found = search(JointsFloat<Ns>{s, &filter}, q), true)) || ...);
            if (!fixed) found = search(JointsFloat<0>{s, &filter}, q);
            return found;
        };
        if (filter.usable) return run_float(Strides{});
    }
    if (float_layout_ && !flat_layout_ && float_ok_) {  // SE(2), SE(3) without wrapped joints
        const PoseFilter filter(q, stride_, float_abs_max_, s.w_rot);
        if (filter.usable) return layout_ == Layout::SE2 ? search(PoseFloat<2, 1>{s, &filter}, q) : search(PoseFloat<3, 2>{s, &filter}, q);
    }
    switch (layout_) {
        case Layout::Joints:
            return joints_wrap_ ? run.template operator()<0, 0, true>(Strides{}) : run.template operator()<0, 0, false>(Strides{});
        case Layout::R2:
            return joints_wrap_ ? run.template operator()<2, 0, true>(None{}) : run.template operator()<2, 0, false>(None{});
        case Layout::R3:
            return joints_wrap_ ? run.template operator()<3, 0, true>(None{}) : run.template operator()<3, 0, false>(None{});
        case Layout::SE2:
            return joints_wrap_ ? run.template operator()<2, 1, true>(None{}) : run.template operator()<2, 1, false>(None{});
        case Layout::SE3:
            return joints_wrap_ ? run.template operator()<3, 2, true>(None{}) : run.template operator()<3, 2, false>(None{});
        case Layout::Generic: break;
    }
    return search(Generic{GenericKernel{&metric_, block_begin_.data(), block_end_.data(), block_begin_.size()}, stride_}, q);
}

std::int64_t nearest_brute_force(const Metric& metric, const std::vector<double>& points, std::size_t count,
                                 const double* q) {
    const std::size_t n = metric.stride();
    assert(points.size() >= count * n);
    std::int64_t best_id = -1;
    double best = kInf;
    for (std::size_t i = 0; i < count; ++i) {
        const double d = distance(metric, q, points.data() + i * n);
        if (d < best) {
            best = d;
            best_id = static_cast<std::int64_t>(i);
        }
    }
    return best_id;
}

}  // namespace qs
