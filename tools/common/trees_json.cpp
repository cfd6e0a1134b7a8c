#include "tools/common/trees_json.hpp"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "engine/core/kinematics.hpp"
#include "engine/core/space.hpp"
#include "tools/common/json_file.hpp"
#include "tools/common/tree_sample.hpp"

namespace qs::cli {

namespace {

constexpr const char* kFormat = "qsplan-trees 1";

// Ten micrometres, as the viewer's data (viewer_data.cpp): finer than any pixel, and a file of
// ten thousand nodes stays small.
double rounded(double v) { return std::round(v * 1e5) / 1e5; }

std::string level_error(const std::string& file, std::size_t k, const std::string& what) {
    return file + ": level " + std::to_string(k) + " " + what +
           " (expected a file written by `qsplan FILE.qs --trees T.json`; write it again)";
}

}  // namespace

TreePoint tree_point(const Model& model) {
    return model.chain.base == BaseKind::Fixed ? TreePoint::LastBody : TreePoint::Base;
}

const char* to_string(TreePoint point) { return point == TreePoint::Base ? "base" : "last body"; }

TreeDrawing draw_tree(const Model& model, std::uint16_t level_index, const TreeView& tree, std::size_t max_nodes) {
    const Level& level = model.levels[level_index];
    TreeDrawing out;
    out.name = level.name;
    out.level = level_index;
    for (std::size_t n = 0; n < tree.size(); ++n) out.nodes += tree.dead[n] ? 0 : 1;
    const std::vector<std::uint32_t> kept = sample_tree(tree, max_nodes);
    out.positions.reserve(3 * kept.size());
    out.parents.reserve(kept.size());
    // Scratch for the kinematics, once per level.
    std::vector<Pose> frames(level.links + 1u), bodies(level.body_end - level.body_begin);
    const bool base = tree_point(model) == TreePoint::Base;
    std::size_t at = 0;  // kept[at] is the node being written
    for (const std::uint32_t n : kept) {
        const double* q = tree.config(n);
        Vec3 p;
        if (base) {
            p = base_position(model.chain, level.base, q);
        } else {
            body_poses(model, level, q, frames.data(), bodies.data());
            p = bodies.back().pos;
        }
        out.positions.insert(out.positions.end(), {rounded(p.x), rounded(p.y), rounded(p.z)});
        const std::uint32_t parent = tree.parents[n];
        if (parent == kNoParent) {
            out.parents.push_back(-1);
        } else {
            // sample_tree keeps parents, and ids ascend: the parent is among kept[0, at).
            const auto it = std::lower_bound(kept.begin(), kept.begin() + static_cast<std::ptrdiff_t>(at), parent);
            out.parents.push_back(static_cast<std::int32_t>(it - kept.begin()));
        }
        ++at;
    }
    return out;
}

std::string trees_json(const Model& model, const std::string& source, std::size_t max_nodes,
                       const std::vector<TreeDrawing>& trees) {
    using nlohmann::json;
    // One level per few lines: its numbers on one line each, so that the header stays readable.
    std::string out = "{\n";
    const std::pair<const char*, json> fields[] = {
        {"format", kFormat},
        {"file", source},
        {"robot", model.robot_name},
        {"point", to_string(tree_point(model))},
        {"max_nodes", max_nodes},
    };
    for (const auto& [k, v] : fields) out += "  \"" + std::string(k) + "\": " + v.dump() + ",\n";
    out += "  \"levels\": [";
    for (std::size_t k = 0; k < trees.size(); ++k) {
        const TreeDrawing& t = trees[k];
        const nlohmann::ordered_json head = {{"name", t.name}, {"space", space_name(model.levels[t.level])}, {"nodes", t.nodes},
                           {"kept", t.size()}};
        std::string h = head.dump();
        h.pop_back();  // the closing brace: positions and parents follow
        out += std::string(k ? "," : "") + "\n    " + h + ",\n     \"positions\": " + json(t.positions).dump() +
               ",\n     \"parents\": " + json(t.parents).dump() + "}";
    }
    out += trees.empty() ? "]\n}\n" : "\n  ]\n}\n";
    return out;
}

Expected<std::vector<TreeDrawing>, std::string> load_trees_json(const std::string& file, const Model& model) {
    auto read = read_json_file(file);
    if (!read) return fail(read.error());
    const nlohmann::json& doc = *read;
    if (!doc.is_object() || !doc.contains("format") || doc["format"] != kFormat)
        return fail(file + ": not a trees file (no \"format\": \"" + std::string(kFormat) +
                    "\"; write one with `qsplan FILE.qs --trees T.json`)");
    if (doc.contains("robot") && doc["robot"] != model.robot_name)
        return fail(file + ": holds the trees of robot " + doc["robot"].dump() + ", not of `" + model.robot_name +
                    "` (render it with the .qs file it was planned from)");
    if (!doc.contains("levels") || !doc["levels"].is_array()) return fail(file + ": no \"levels\" array");
    std::vector<TreeDrawing> out;
    std::size_t k = 0;
    for (const nlohmann::json& l : doc["levels"]) {
        if (!l.is_object() || !l.contains("name") || !l["name"].is_string())
            return fail(level_error(file, k, "has no \"name\""));
        TreeDrawing t;
        t.name = l["name"].get<std::string>();
        std::size_t index = 0;
        while (index < model.levels.size() && model.levels[index].name != t.name) ++index;
        if (index == model.levels.size())
            return fail(level_error(file, k, "is `" + t.name + "`, which robot `" + model.robot_name + "` does not have"));
        t.level = static_cast<std::uint16_t>(index);
        if (!l.contains("positions") || !l["positions"].is_array() || !l.contains("parents") || !l["parents"].is_array())
            return fail(level_error(file, k, "(`" + t.name + "`) lacks a \"positions\" or \"parents\" array"));
        const nlohmann::json &positions = l["positions"], &parents = l["parents"];
        if (positions.size() != 3 * parents.size())
            return fail(level_error(file, k, "(`" + t.name + "`) has " + std::to_string(positions.size()) +
                                                 " position numbers for " + std::to_string(parents.size()) +
                                                 " nodes; there must be 3 per node"));
        for (const nlohmann::json& v : positions) {
            if (!v.is_number() || !std::isfinite(v.get<double>()))
                return fail(level_error(file, k, "(`" + t.name + "`) holds a position that is not a finite number"));
            t.positions.push_back(v.get<double>());
        }
        for (std::size_t i = 0; i < parents.size(); ++i) {
            const nlohmann::json& p = parents[i];
            const bool root = i == 0;
            if (!p.is_number_integer() || (root ? p.get<std::int64_t>() != -1
                                                : p.get<std::int64_t>() < 0 || p.get<std::int64_t>() >= static_cast<std::int64_t>(i)))
                return fail(level_error(file, k, "(`" + t.name + "`): node " + std::to_string(i) + "'s parent " + p.dump() +
                                                     (root ? " should be -1 (the root)" : " is not an earlier node")));
            t.parents.push_back(static_cast<std::int32_t>(p.get<std::int64_t>()));
        }
        t.nodes = l.contains("nodes") && l["nodes"].is_number_unsigned() ? l["nodes"].get<std::uint64_t>() : t.size();
        out.push_back(std::move(t));
        ++k;
    }
    return out;
}

}  // namespace qs::cli
