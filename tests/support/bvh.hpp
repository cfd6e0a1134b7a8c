#pragma once
// A flat bounding-volume hierarchy over axis-aligned boxes, built top down and stored depth first
// (a node's left child follows it), queried with a caller-owned stack. The checker does not use
// it (engine/collision/broadphase.hpp: its grids and masks test fewer boxes per body);
// it stays here as a reference broad phase for the tests.
#include <cstdint>
#include <span>
#include <vector>

#include "engine/collision/broadphase.hpp"

namespace qs {

class Bvh {
public:
    struct Node {
        Aabb box;
        std::uint32_t first = 0;  // leaf: first slot in items; inner: index of the right child
        std::uint32_t count = 0;  // leaf: item count (> 0); inner: 0
    };

    Bvh() = default;
    // Items are numbered by their position in `boxes`.
    explicit Bvh(std::span<const Aabb> boxes, std::uint32_t leaf_size = 4);

    // Calls hit(item) for every item whose box overlaps `query`, in tree order, until hit
    // returns true; returns whether it did. `stack` holds at least stack_size() entries.
    template <class Hit>
    bool any(const Aabb& query, std::uint32_t* stack, Hit&& hit) const {
        if (nodes_.empty()) return false;
        std::uint32_t top = 0;
        stack[top++] = 0;
        while (top > 0) {
            const Node& n = nodes_[stack[--top]];
            if (!overlaps(n.box, query)) continue;
            if (n.count > 0) {
                for (std::uint32_t k = n.first; k < n.first + n.count; ++k)
                    if (overlaps(item_box_[k], query) && hit(items_[k])) return true;
            } else {
                const auto self = static_cast<std::uint32_t>(&n - nodes_.data());
                stack[top++] = n.first;
                stack[top++] = self + 1;
            }
        }
        return false;
    }

    [[nodiscard]] std::size_t stack_size() const { return depth_ + 2; }
    [[nodiscard]] std::span<const Node> nodes() const { return nodes_; }
    [[nodiscard]] std::size_t size() const { return items_.size(); }

private:
    std::uint32_t build(std::uint32_t begin, std::uint32_t end, std::uint32_t depth,
                        std::span<const Aabb> boxes);

    std::vector<Node> nodes_;
    std::vector<std::uint32_t> items_;  // item numbers in leaf order
    std::vector<Aabb> item_box_;        // their boxes, in the same order
    std::uint32_t leaf_size_ = 4;
    std::uint32_t depth_ = 0;
};

}  // namespace qs
