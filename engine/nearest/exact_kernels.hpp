#pragma once
// The nearest index's leaf scans in doubles (nearest.hpp): a kernel per Metric::layout, with the
// stride fixed at compile time for the common joint-only strides, and a generic one for any
// other metric. Each offers a leaf's nodes with qs::distance's exact value. Internal to the index.
#include <cstring>

#include "engine/nearest/bounds.hpp"

namespace qs::nearest_detail {
// Internal linkage: each translation unit that includes this keeps its own copy, so that GCC
// inlines and specialises it as it would a file's own functions.
namespace {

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

// One leaf as search() hands it to a kernel.
struct LeafView {
    const std::uint32_t* ids;
    std::uint32_t count;
    const double* points;  // the tree's buffer, stride doubles per id
    const std::uint64_t* erased;
    const float* coords;   // the bucket's float copy (JointsFloat only)
};

inline bool erased_in(const std::uint64_t* bits, std::uint32_t id) { return (bits[id >> 6] >> (id & 63)) & 1; }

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
}  // namespace qs::nearest_detail
