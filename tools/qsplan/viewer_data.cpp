#include "tools/qsplan/viewer_data.hpp"

#include <cmath>
#include <string>

#include "engine/planner/fiber.hpp"
#include "engine/core/kinematics.hpp"
#include "engine/core/space.hpp"
#include "tools/qsplan/content_box.hpp"

namespace qs::cli {

namespace {

// Five decimals (10 micrometres in metre-sized worlds) is finer than a pixel and keeps a page
// of a few hundred states small; the shortest decimal form of the rounded value is what prints.
double rounded(double v) { return std::round(v * 1e5) / 1e5; }

nlohmann::json vec(Vec3 v) { return {rounded(v.x), rounded(v.y), rounded(v.z)}; }

void append_pose(nlohmann::json& out, const Pose& p) {
    for (double v : {p.pos.x, p.pos.y, p.pos.z}) out.push_back(rounded(v));
    for (double v : p.rot.m) out.push_back(rounded(v));
}

// The level's bodies at configuration q of that level, appended to `out`.
void append_bodies(nlohmann::json& out, const Model& m, const Level& level, const double* q) {
    std::vector<Pose> frames(level.links + 1u), poses(level.body_end - level.body_begin);
    body_poses(m, level, q, frames.data(), poses.data());
    for (const Pose& p : poses) append_pose(out, p);
}

nlohmann::json shape(ShapeKind kind, Vec3 half, double radius) {
    switch (kind) {
        case ShapeKind::Box: return {{"kind", "box"}, {"half", vec(half)}};
        case ShapeKind::Sphere: return {{"kind", "sphere"}, {"radius", rounded(radius)}};
        case ShapeKind::Capsule:
            return {{"kind", "capsule"}, {"half_length", rounded(half.x)}, {"radius", rounded(radius)}};
    }
    return {};
}

nlohmann::json obstacles(const Obstacles& o) {
    nlohmann::json out = nlohmann::json::array();
    const auto add = [&](nlohmann::json s, const std::string& name, const Pose& pose) {
        s["name"] = name;
        s["pose"] = nlohmann::json::array();
        append_pose(s["pose"], pose);
        out.push_back(std::move(s));
    };
    for (std::size_t i = 0; i < o.box_pose.size(); ++i)
        add(shape(ShapeKind::Box, o.box_half[i], 0), o.box_name[i], o.box_pose[i]);
    for (std::size_t i = 0; i < o.sphere_center.size(); ++i) {
        Pose at;
        at.pos = o.sphere_center[i];
        add(shape(ShapeKind::Sphere, {}, o.sphere_radius[i]), o.sphere_name[i], at);
    }
    for (std::size_t i = 0; i < o.capsule_pose.size(); ++i)
        add(shape(ShapeKind::Capsule, {o.capsule_half_length[i], 0, 0}, o.capsule_radius[i]), o.capsule_name[i],
            o.capsule_pose[i]);
    return out;
}

// The animation's states: each waypoint, then kStatesPerSegment - 1 interpolated states up to the
// next one; `waypoint` gets each waypoint's state index, `length` each state's metric distance
// from the start along the path (the page plays at constant metric speed).
std::vector<double> animation_states(const Level& full, const std::vector<double>& path,
                                     std::vector<std::size_t>& waypoint, std::vector<double>& length) {
    const Metric metric = metric_for(full);
    const std::size_t stride = full.stride, n = path.size() / stride;
    std::vector<double> states, q(stride);
    double at = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const double* a = &path[i * stride];
        waypoint.push_back(states.size() / stride);
        states.insert(states.end(), a, a + stride);
        length.push_back(at);
        if (i + 1 == n) break;
        const double* b = a + stride;
        const double segment = distance(metric, a, b);
        for (int k = 1; k < kStatesPerSegment; ++k) {
            const double t = double(k) / kStatesPerSegment;
            interpolate(metric, a, b, t, q.data());
            states.insert(states.end(), q.begin(), q.end());
            length.push_back(at + t * segment);
        }
        at += segment;
    }
    return states;
}

// One level's bodies at start, goal and, if any, at every animation state projected onto it.
nlohmann::json level_data(const Model& m, const Level& level, const std::vector<double>& states) {
    const Level& full = m.full_level();
    nlohmann::json out = {{"name", level.name},
                          {"space", space_name(level)},
                          {"body_begin", level.body_begin},
                          {"body_end", level.body_end},
                          {"start", nlohmann::json::array()},
                          {"goal", nlohmann::json::array()},
                          {"poses", nlohmann::json::array()}};
    std::vector<double> q(level.stride);
    const auto at = [&](const double* full_q, nlohmann::json& into) {
        if (level.full) {
            append_bodies(into, m, level, full_q);
            return;
        }
        project(full, level, full_q, q.data());
        append_bodies(into, m, level, q.data());
    };
    at(m.problem.start.data(), out["start"]);
    at(m.problem.goal.data(), out["goal"]);
    for (std::size_t i = 0; i + full.stride <= states.size(); i += full.stride) at(&states[i], out["poses"]);
    return out;
}

}  // namespace

nlohmann::json viewer_data(const Model& m, const std::vector<double>& path, std::span<const std::uint16_t> sequence,
                           const std::vector<TreeDrawing>& trees) {
    const Level& full = m.full_level();
    nlohmann::json shapes = nlohmann::json::array();
    for (std::size_t b = 0; b < m.bodies.size(); ++b) {
        nlohmann::json s = shape(m.bodies.kind[b], m.bodies.half[b], m.bodies.radius[b]);
        s["name"] = m.bodies.name[b];
        shapes.push_back(std::move(s));
    }
    std::vector<std::size_t> waypoint;
    std::vector<double> length;
    const std::vector<double> states = animation_states(full, path, waypoint, length);
    for (double& l : length) l = rounded(l);

    nlohmann::json levels = nlohmann::json::array();
    for (std::uint16_t k : sequence)
        if (!m.levels[k].full) levels.push_back(level_data(m, m.levels[k], states));
    nlohmann::json tree_data = nlohmann::json::array();
    for (const TreeDrawing& t : trees)
        tree_data.push_back({{"name", t.name}, {"space", space_name(m.levels[t.level])},
                             {"full", m.levels[t.level].full}, {"nodes", t.nodes},
                             {"positions", t.positions}, {"parents", t.parents}});
    const Aabb frame = content_box(m, path);
    return {{"robot", m.robot_name},
            {"space", space_name(full)},
            {"world", m.world == WorldKind::Plane ? "plane" : "space"},
            {"bounds", {vec(m.world_lower), vec(m.world_upper)}},
            {"shapes", std::move(shapes)},
            {"obstacles", obstacles(m.obstacles)},
            {"robot_bodies", level_data(m, full, states)},
            {"states", states.size() / full.stride},
            {"waypoints", waypoint},
            {"length", length},
            {"levels", std::move(levels)},
            {"trees", std::move(tree_data)},
            {"frame", {vec(frame.lo), vec(frame.hi)}}};
}

}  // namespace qs::cli
