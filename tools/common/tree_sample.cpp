#include "tools/common/tree_sample.hpp"

#include <algorithm>
#include <cassert>
#include <utility>

#include "engine/core/rng.hpp"

namespace qs {

std::vector<std::uint32_t> sample_tree(const TreeView& tree, std::size_t max_nodes, std::uint64_t seed) {
    assert(max_nodes >= 1);
    std::vector<std::uint32_t> live;
    live.reserve(tree.size());
    for (std::size_t n = 0; n < tree.size(); ++n)
        if (!tree.dead[n]) live.push_back(static_cast<std::uint32_t>(n));
    if (live.size() <= max_nodes) return live;

    // Fisher-Yates with the planner's generator: the same order on every platform.
    Rng rng(seed);
    for (std::size_t i = live.size(); i > 1; --i) std::swap(live[i - 1], live[rng.below(i)]);
    std::vector<std::uint8_t> kept(tree.size(), 0);
    std::vector<std::uint32_t> climb;  // a candidate's ancestors not kept yet, the candidate first
    std::size_t count = 0;
    for (const std::uint32_t c : live) {
        climb.clear();
        for (std::uint32_t n = c; n != kNoParent && !kept[n]; n = tree.parents[n]) climb.push_back(n);
        // The part that fits, from the kept set (or the root) down; then stop: what is left of the
        // budget is less than one more root path, and trying further candidates would cost a
        // walk to the root each.
        const std::size_t take = std::min(climb.size(), max_nodes - count);
        for (std::size_t i = climb.size() - take; i < climb.size(); ++i) kept[climb[i]] = 1;
        count += take;
        if (take < climb.size() || count == max_nodes) break;
    }
    std::vector<std::uint32_t> out;
    out.reserve(count);
    for (std::size_t n = 0; n < tree.size(); ++n)
        if (kept[n]) out.push_back(static_cast<std::uint32_t>(n));
    return out;
}

}  // namespace qs
