#pragma once
// The trees file: `qsplan FILE.qs --trees T.json` writes each level's search tree as points in the
// world and edges, and `qsplan render --trees T.json` draws them (the paper's figure 3). Format
// (docs/trees-json.md):
//   {"format": "qsplan-trees 1", "file": ..., "robot": ..., "point": "base" | "last body",
//    "max_nodes": N,
//    "levels": [{"name": ..., "space": ..., "nodes": LIVE, "kept": K,
//                "positions": [x0, y0, z0, x1, ...],   (3 K numbers, metres, world frame)
//                "parents": [-1, p1, ...]}, ...]}      (K indices into this level's list)
// Levels in the sequence's order, smallest first (one the run never reached has no nodes).
// parents[0] = -1 (the root, the level's start) and 0 <= parents[i] < i otherwise. A level with more than N live nodes keeps a subset
// closed under parents (tools/common/tree_sample.hpp); dead (invalidated) nodes are never written.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/core/expected.hpp"
#include "engine/core/model.hpp"
#include "engine/planner/tree.hpp"

namespace qs::cli {

// The point a tree node is drawn at: the base's origin for a robot with a free base (every level
// keeps the base), else the origin of the level's last body (a fixed arm's reach).
enum class TreePoint : std::uint8_t { Base, LastBody };
[[nodiscard]] TreePoint tree_point(const Model& model);
[[nodiscard]] const char* to_string(TreePoint point);

struct TreeDrawing {
    std::string name;                   // the level's name
    std::uint16_t level = 0;            // its index in Model::levels
    std::uint64_t nodes = 0;            // live nodes of the whole tree
    std::vector<double> positions;      // x y z per kept node
    std::vector<std::int32_t> parents;  // per kept node: index of its parent, -1 for the root

    [[nodiscard]] std::size_t size() const { return parents.size(); }
};

// Level `level`'s tree with at most max_nodes (>= 1) nodes, at the model's tree_point.
[[nodiscard]] TreeDrawing draw_tree(const Model& model, std::uint16_t level, const TreeView& tree,
                                    std::size_t max_nodes);

// The file's text; `source` is the .qs file named in it.
[[nodiscard]] std::string trees_json(const Model& model, const std::string& source, std::size_t max_nodes,
                                     const std::vector<TreeDrawing>& trees);

// The trees of `file`, checked against the format above and `model` (the robot and every level
// name must be the model's). The error names the file and what is wrong.
[[nodiscard]] Expected<std::vector<TreeDrawing>, std::string> load_trees_json(const std::string& file,
                                                                              const Model& model);

}  // namespace qs::cli
