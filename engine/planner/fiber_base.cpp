#include "engine/planner/fiber_base.hpp"

#include <cassert>

namespace qs {

std::uint32_t random_live(const Tree& tree, Rng& rng) {
    // Rejection keeps the choice uniform over live nodes; dead ones are rare (rejected paths).
    for (int tries = 0; tries < 64; ++tries) {
        const auto id = static_cast<std::uint32_t>(rng.below(tree.size()));
        if (!tree.dead(id)) return id;
    }
    for (std::uint32_t id = 0; id < tree.size(); ++id)
        if (!tree.dead(id)) return id;
    return 0;
}

namespace {

// A uniformly chosen live node other than the root (node 0); kNoParent when there is none.
std::uint32_t random_live_child(const Tree& tree, Rng& rng) {
    if (tree.live() < 2) return kNoParent;
    for (int tries = 0; tries < 64; ++tries) {
        const auto id = static_cast<std::uint32_t>(1 + rng.below(tree.size() - 1));
        if (!tree.dead(id)) return id;
    }
    for (std::uint32_t id = 1; id < tree.size(); ++id)
        if (!tree.dead(id)) return id;
    return kNoParent;
}

}  // namespace

const double* sample_fiber_base(const Tree& tree, const Metric& m, FiberBase mode, Rng& rng, double* scratch) {
    assert(tree.size() > 0 && tree.parent(0) == kNoParent);
    if (mode == FiberBase::Vertex) return tree.config(random_live(tree, rng));
    const std::uint32_t child = random_live_child(tree, rng);
    if (child == kNoParent) return tree.config(0);
    // A live node's parent is live: kill_subtree kills whole subtrees.
    interpolate(m, tree.config(tree.parent(child)), tree.config(child), rng.uniform01(), scratch);
    return scratch;
}

}  // namespace qs
