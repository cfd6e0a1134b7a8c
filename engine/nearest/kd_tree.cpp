// The nearest index's kd-tree (nearest.hpp): construction, inserts with scapegoat rebuilds,
// lazy erases, the nodes' boxes and the float copies kept beside the buckets.
#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <utility>

#include "engine/nearest/bounds.hpp"
#include "engine/nearest/nearest.hpp"

namespace qs {

using namespace nearest_detail;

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
    const MetricLayout layout = metric_.layout;
    if (!metric_.joints_wrap && layout == MetricLayout::Joints) initial_floats_ = Floats::FlatScan;
    else if (!metric_.joints_wrap && (layout == MetricLayout::SE2 || layout == MetricLayout::SE3)) initial_floats_ = Floats::Pose;
    floats_ = initial_floats_;
    // AVX-512 has no key kernel of its own: 16 lanes would leave most of a small leaf's empty.
    const SimdIsa isa = default_simd();
    set_simd(isa == SimdIsa::Avx512 ? SimdIsa::Avx2 : isa);
}

void NearestIndex::drop_flat() {
    if (floats_ == Floats::FlatScan) floats_ = Floats::JointsTree;
    std::vector<float>().swap(flat_);  // (`flat_ = {}` would keep the capacity)
}

void NearestIndex::drop_floats() {
    floats_ = Floats::Exact;
    std::vector<float>().swap(flat_);
    std::vector<float>().swap(bucket_f_);
}

void NearestIndex::reserve(std::size_t nodes) {
    // Leaves average about 70% full and a binary tree has as many inner nodes as leaves.
    const std::size_t leaves = nodes * 10 / (7 * kBucket) + 1;
    nodes_.reserve(2 * leaves);
    boxes_.reserve(4 * leaves * stride_);
    bucket_ids_.reserve(leaves * kBucket);
    // (Not the flat copy: planners reserve for more nodes than most trees reach.)
    if (leaf_floats()) bucket_f_.reserve(leaves * kBucket * stride_);
    erased_bits_.reserve(nodes / 64 + 1);
}

void NearestIndex::clear() {
    nodes_.clear();
    boxes_.clear();
    bucket_ids_.clear();
    bucket_f_.clear();
    flat_.clear();
    floats_ = initial_floats_;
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
    if (leaf_floats()) bucket_f_.resize(bucket_f_.size() + kBucket * stride_);
    return static_cast<std::uint32_t>(bucket_ids_.size() / kBucket - 1);
}

void NearestIndex::put(std::uint32_t bucket, std::uint32_t slot, std::uint32_t id) {
    bucket_ids_[static_cast<std::size_t>(bucket) * kBucket + slot] = id;
    if (leaf_floats() && !put_floats(bucket_f_.data() + static_cast<std::size_t>(bucket) * kBucket * stride_ + slot, id))
        drop_floats();
}

bool NearestIndex::put_floats(float* c, std::uint32_t id) {
    const double* p = points_->data() + static_cast<std::size_t>(id) * stride_;
    bool ok = true;
    for (std::size_t k = 0; k < stride_; ++k) {
        // Beyond the float filters' range (see JointsFilter): queries take the double kernels.
        if (!(std::fabs(p[k]) <= 1e30)) {
            ok = false;
            c[k * kBucket] = 0;
        } else {
            c[k * kBucket] = static_cast<float>(p[k]);
            float_abs_max_ = std::max(float_abs_max_, std::fabs(p[k]));
        }
    }
    return ok;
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
    if (floats_ == Floats::FlatScan && inserted_ > flat_max_) drop_flat();
    if (floats_ == Floats::FlatScan) {
        if (id % kBucket == 0) flat_.resize(flat_.size() + kBucket * stride_);
        if (!put_floats(flat_.data() + static_cast<std::size_t>(id / kBucket) * kBucket * stride_ + id % kBucket, id))
            drop_floats();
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
    if (floats_ == Floats::FlatScan) {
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

}  // namespace qs
