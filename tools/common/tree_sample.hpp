#pragma once
// Which nodes of a planner tree `qsplan --trees` writes when the tree is too big to draw whole.
// The kept set is closed under parents, so every kept node's edge is a real tree edge: it is the
// union of whole root paths to live nodes taken in a fixed pseudo-random order (seeded, the same
// set on every run), so the kept nodes spread over the tree as its nodes do, reach its leaves
// (where a tree got stuck) and never float free of the root.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/planner/tree.hpp"

namespace qs {

inline constexpr std::size_t kDefaultTreeNodes = 2000;

// Node ids, ascending (a parent before its children): every live node when there are at most
// `max_nodes` (>= 1), else at most `max_nodes` live nodes, the root among them, each kept node's
// parent kept. An empty tree gives none.
[[nodiscard]] std::vector<std::uint32_t> sample_tree(const TreeView& tree, std::size_t max_nodes,
                                                     std::uint64_t seed = 1);

}  // namespace qs
