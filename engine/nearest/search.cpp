// The nearest index's queries (nearest.hpp): the depth-first search over the kd-tree, and which
// scan a query takes: the flat scan, a float filter or an exact kernel for the metric's layout.
#include <array>
#include <cassert>
#include <utility>

#include "engine/nearest/bounds.hpp"
#include "engine/nearest/exact_kernels.hpp"
#include "engine/nearest/flat_scan.hpp"
#include "engine/nearest/float_filters.hpp"
#include "engine/nearest/nearest.hpp"

namespace qs {

using namespace nearest_detail;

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
    // How far the flat scan beats the kd-tree grows with the dimension (the kd-tree's pruning
    // weakens), and the SSE2 kernel scans at half the AVX2 kernel's speed.
    const std::size_t per = isa_ == SimdIsa::Avx2 ? 64 : 16;
    const std::size_t reach = std::min<std::size_t>(kFlatMax, per * stride_ * stride_);
    flat_max_ = initial_floats_ == Floats::FlatScan ? static_cast<std::uint32_t>(reach) : 0;
    if (inserted_ > flat_max_) drop_flat();
    return true;
}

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
                                 leaf_floats() ? bucket_f_.data() + b * kBucket * n : nullptr},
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
    const MetricLayout layout = metric_.layout;
    const bool wrap = metric_.joints_wrap;
    Shape s{stride_, metric_.joints_begin, metric_.joints_begin < stride_, 0, wrapped_.data()};
    if (layout == MetricLayout::SE2 || layout == MetricLayout::SE3) s.w_rot = metric_.block_weight[1];
    // The kernel for the layout, with the stride fixed at compile time where it is one of these.
    std::int64_t found = -1;
    const auto run = [&]<int P, int R, bool W, std::size_t... Ns>(std::index_sequence<Ns...>) {
        const bool fixed = ((stride_ == Ns && (found = search(Specialised<Kernel<P, R, W, Ns>>{s}, q), true)) || ...);
        if (!fixed) found = search(Specialised<Kernel<P, R, W, 0>>{s}, q);
        return found;
    };
    using Strides = std::index_sequence<1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12>;  // joint-only levels
    using None = std::index_sequence<>;  // the others: the stride read at run time
    if (floats_ == Floats::FlatScan || floats_ == Floats::JointsTree) {
        const JointsFilter filter(q, stride_, slack_abs_);
        if (filter.usable && floats_ == Floats::FlatScan)
            return scan_flat(keys_, filter, flat_.data(), static_cast<std::uint32_t>(inserted_), stride_,
                             points_->data(), erased_bits_.data(), q, slack_abs_);
        const auto run_float = [&]<std::size_t... Ns>(std::index_sequence<Ns...>) {
            const bool fixed = ((stride_ == Ns && (found = search(JointsFloat<Ns>{s, &filter}, q), true)) || ...);
            if (!fixed) found = search(JointsFloat<0>{s, &filter}, q);
            return found;
        };
        if (filter.usable) return run_float(Strides{});
    }
    if (floats_ == Floats::Pose) {  // SE(2), SE(3) without wrapped joints
        const PoseFilter filter(q, stride_, float_abs_max_, s.w_rot);
        if (filter.usable)
            return layout == MetricLayout::SE2 ? search(PoseFloat<2, 1>{s, &filter}, q) : search(PoseFloat<3, 2>{s, &filter}, q);
    }
    switch (layout) {
        case MetricLayout::Joints:
            return wrap ? run.template operator()<0, 0, true>(Strides{}) : run.template operator()<0, 0, false>(Strides{});
        case MetricLayout::R2:
            return wrap ? run.template operator()<2, 0, true>(None{}) : run.template operator()<2, 0, false>(None{});
        case MetricLayout::R3:
            return wrap ? run.template operator()<3, 0, true>(None{}) : run.template operator()<3, 0, false>(None{});
        case MetricLayout::SE2:
            return wrap ? run.template operator()<2, 1, true>(None{}) : run.template operator()<2, 1, false>(None{});
        case MetricLayout::SE3:
            return wrap ? run.template operator()<3, 2, true>(None{}) : run.template operator()<3, 2, false>(None{});
        case MetricLayout::Generic: break;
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
