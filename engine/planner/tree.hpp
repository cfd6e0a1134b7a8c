#pragma once
// One level's search tree: configurations back to back (the level's stride each), a parent index
// per node and a dead flag for nodes invalidated lazily. Nodes are only appended, and a child
// always has a larger id than its parent, which makes subtree invalidation one forward pass.
#include <cassert>
#include <cstdint>
#include <span>
#include <vector>

namespace qs {

inline constexpr std::uint32_t kNoParent = 0xffffffffU;

// Read-only spans over a tree's own buffers (no copy), for readers outside the planner such as
// `qsplan --trees`; valid until the tree next changes. Node n's configuration is
// configs[n * stride, (n + 1) * stride); parents[n] < n, kNoParent for the root; dead[n] != 0 when
// its subtree was invalidated (a dead node's descendants are all dead, so the live nodes are
// closed under parents).
struct TreeView {
    std::uint16_t stride = 0;
    std::span<const double> configs;
    std::span<const std::uint32_t> parents;
    std::span<const std::uint8_t> dead;

    [[nodiscard]] std::size_t size() const { return parents.size(); }
    [[nodiscard]] const double* config(std::size_t n) const { return configs.data() + n * stride; }
};

class Tree {
public:
    Tree() = default;
    Tree(std::uint16_t stride, std::size_t reserve_nodes) { reset(stride, reserve_nodes); }

    void reset(std::uint16_t stride, std::size_t reserve_nodes) {
        stride_ = stride;
        q_.clear();
        parent_.clear();
        dead_.clear();
        live_ = 0;
        q_.reserve(reserve_nodes * stride);
        parent_.reserve(reserve_nodes);
        dead_.reserve(reserve_nodes);
    }

    // The root passes kNoParent.
    std::uint32_t add(const double* q, std::uint32_t parent) {
        assert(parent == kNoParent || parent < size());
        const auto id = static_cast<std::uint32_t>(parent_.size());
        q_.insert(q_.end(), q, q + stride_);
        parent_.push_back(parent);
        dead_.push_back(0);
        ++live_;
        return id;
    }

    [[nodiscard]] const double* config(std::uint32_t id) const { return q_.data() + std::size_t{id} * stride_; }
    [[nodiscard]] std::uint32_t parent(std::uint32_t id) const { return parent_[id]; }
    [[nodiscard]] bool dead(std::uint32_t id) const { return dead_[id] != 0; }
    [[nodiscard]] std::size_t size() const { return parent_.size(); }
    [[nodiscard]] std::size_t live() const { return live_; }
    [[nodiscard]] std::uint16_t stride() const { return stride_; }
    // The flat configuration buffer, for the nearest-neighbour index.
    [[nodiscard]] const std::vector<double>& configs() const { return q_; }
    [[nodiscard]] TreeView view() const { return {stride_, q_, parent_, dead_}; }

    // Marks `id` and all its descendants dead, calling on_kill(node) for each node newly marked.
    // Returns how many nodes died.
    template <class OnKill>
    std::size_t kill_subtree(std::uint32_t id, OnKill&& on_kill) {
        assert(id < size() && parent_[id] != kNoParent);
        std::size_t killed = 0;
        const auto kill = [&](std::uint32_t n) {
            dead_[n] = 1;
            --live_;
            ++killed;
            on_kill(n);
        };
        if (!dead_[id]) kill(id);
        for (std::size_t i = std::size_t{id} + 1; i < parent_.size(); ++i)
            if (!dead_[i] && dead_[parent_[i]]) kill(static_cast<std::uint32_t>(i));
        return killed;
    }

    // Bytes the nodes occupy (not counting spare capacity).
    [[nodiscard]] std::size_t memory_bytes() const {
        return size() * (stride_ * sizeof(double) + sizeof(std::uint32_t) + sizeof(std::uint8_t));
    }

private:
    std::uint16_t stride_ = 0;
    std::vector<double> q_;
    std::vector<std::uint32_t> parent_;
    std::vector<std::uint8_t> dead_;
    std::size_t live_ = 0;
};

}  // namespace qs
