#include "tests/support/bvh.hpp"

#include <algorithm>

namespace qs {

namespace {

double centre(const Aabb& b, int axis) {
    switch (axis) {
        case 0: return b.lo.x + b.hi.x;
        case 1: return b.lo.y + b.hi.y;
        default: return b.lo.z + b.hi.z;
    }
}

Aabb merge(const Aabb& a, const Aabb& b) {
    return {{std::min(a.lo.x, b.lo.x), std::min(a.lo.y, b.lo.y), std::min(a.lo.z, b.lo.z)},
            {std::max(a.hi.x, b.hi.x), std::max(a.hi.y, b.hi.y), std::max(a.hi.z, b.hi.z)}};
}

}  // namespace

Bvh::Bvh(std::span<const Aabb> boxes, std::uint32_t leaf_size) : leaf_size_(std::max(leaf_size, 1u)) {
    const auto n = static_cast<std::uint32_t>(boxes.size());
    items_.resize(n);
    for (std::uint32_t i = 0; i < n; ++i) items_[i] = i;
    if (n == 0) return;
    nodes_.reserve(2 * n);
    build(0, n, 0, boxes);
    item_box_.resize(n);
    for (std::uint32_t k = 0; k < n; ++k) item_box_[k] = boxes[items_[k]];
}

// Median split along the widest axis of the item centres: depth stays ~log2(n / leaf_size).
std::uint32_t Bvh::build(std::uint32_t begin, std::uint32_t end, std::uint32_t depth,
                         std::span<const Aabb> boxes) {
    depth_ = std::max(depth_, depth);
    const auto index = static_cast<std::uint32_t>(nodes_.size());
    nodes_.push_back({});
    Aabb box = boxes[items_[begin]];
    Aabb cbox{{centre(box, 0), centre(box, 1), centre(box, 2)}, {centre(box, 0), centre(box, 1), centre(box, 2)}};
    for (std::uint32_t k = begin + 1; k < end; ++k) {
        const Aabb& b = boxes[items_[k]];
        box = merge(box, b);
        const Vec3 c{centre(b, 0), centre(b, 1), centre(b, 2)};
        cbox = merge(cbox, {c, c});
    }
    nodes_[index].box = box;
    if (end - begin <= leaf_size_) {
        nodes_[index].first = begin;
        nodes_[index].count = end - begin;
        return index;
    }
    const Vec3 ext = cbox.hi - cbox.lo;
    const int axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : (ext.y >= ext.z ? 1 : 2);
    const std::uint32_t mid = begin + (end - begin) / 2;
    std::nth_element(items_.begin() + begin, items_.begin() + mid, items_.begin() + end,
                     [&](std::uint32_t a, std::uint32_t b) { return centre(boxes[a], axis) < centre(boxes[b], axis); });
    build(begin, mid, depth + 1, boxes);
    const std::uint32_t right = build(mid, end, depth + 1, boxes);
    nodes_[index].first = right;
    nodes_[index].count = 0;
    return index;
}

}  // namespace qs
