#include "tools/qsplan/content_box.hpp"

#include <algorithm>
#include <cmath>

#include "engine/core/kinematics.hpp"
#include "engine/core/space.hpp"
#include "tools/qsplan/viewer_data.hpp"

namespace qs::cli {

namespace {

// The box of a box with half extents `half` (a capsule: its segment along local x, grown by r).
Aabb oriented_box(const Pose& pose, Vec3 half, double grow) {
    const Mat3& r = pose.rot;
    Vec3 e;
    e.x = std::fabs(r.m[0]) * half.x + std::fabs(r.m[1]) * half.y + std::fabs(r.m[2]) * half.z + grow;
    e.y = std::fabs(r.m[3]) * half.x + std::fabs(r.m[4]) * half.y + std::fabs(r.m[5]) * half.z + grow;
    e.z = std::fabs(r.m[6]) * half.x + std::fabs(r.m[7]) * half.y + std::fabs(r.m[8]) * half.z + grow;
    return {pose.pos - e, pose.pos + e};
}

Aabb sphere_box(Vec3 c, double r) { return {c - Vec3{r, r, r}, c + Vec3{r, r, r}}; }

Aabb intersect(const Aabb& a, const Aabb& b) {
    return {{std::max(a.lo.x, b.lo.x), std::max(a.lo.y, b.lo.y), std::max(a.lo.z, b.lo.z)},
            {std::min(a.hi.x, b.hi.x), std::min(a.hi.y, b.hi.y), std::min(a.hi.z, b.hi.z)}};
}

void add_robot(Aabb& box, const Model& m, const double* q, std::vector<Pose>& frames, std::vector<Pose>& poses) {
    const Level& full = m.full_level();
    body_poses(m, full, q, frames.data(), poses.data());
    for (std::uint32_t b = full.body_begin; b < full.body_end; ++b) box.add(body_box(m, b, poses[b - full.body_begin]));
}

}  // namespace

void Aabb::add(const Aabb& b) {
    if (b.empty()) return;
    lo = {std::min(lo.x, b.lo.x), std::min(lo.y, b.lo.y), std::min(lo.z, b.lo.z)};
    hi = {std::max(hi.x, b.hi.x), std::max(hi.y, b.hi.y), std::max(hi.z, b.hi.z)};
}

Aabb body_box(const Model& m, std::size_t b, const Pose& pose) {
    switch (m.bodies.kind[b]) {
        case ShapeKind::Box: return oriented_box(pose, m.bodies.half[b], 0);
        case ShapeKind::Sphere: return sphere_box(pose.pos, m.bodies.radius[b]);
        case ShapeKind::Capsule: return oriented_box(pose, {m.bodies.half[b].x, 0, 0}, m.bodies.radius[b]);
    }
    return {};
}

Aabb content_box(const Model& m, const std::vector<double>& path) {
    const Level& full = m.full_level();
    std::vector<Pose> frames(full.links + 1u), poses(full.body_end - full.body_begin);
    Aabb robot;
    add_robot(robot, m, m.problem.start.data(), frames, poses);
    add_robot(robot, m, m.problem.goal.data(), frames, poses);
    const Metric metric = metric_for(full);
    const std::size_t stride = full.stride, n = path.size() / stride;
    std::vector<double> q(stride);
    for (std::size_t i = 0; i < n; ++i) {
        const double* a = &path[i * stride];
        add_robot(robot, m, a, frames, poses);
        for (int k = 1; i + 1 < n && k < kStatesPerSegment; ++k) {
            interpolate(metric, a, a + stride, double(k) / kStatesPerSegment, q.data());
            add_robot(robot, m, q.data(), frames, poses);
        }
    }
    const Vec3 side = robot.hi - robot.lo;
    const double least = 0.05 * std::max({side.x, side.y, side.z});
    const Vec3 grow{std::max(0.25 * side.x, least), std::max(0.25 * side.y, least), std::max(0.25 * side.z, least)};
    const Aabb near{robot.lo - grow, robot.hi + grow};
    Aabb out = robot;
    const Obstacles& o = m.obstacles;
    for (std::size_t i = 0; i < o.box_pose.size(); ++i) out.add(intersect(oriented_box(o.box_pose[i], o.box_half[i], 0), near));
    for (std::size_t i = 0; i < o.sphere_center.size(); ++i)
        out.add(intersect(sphere_box(o.sphere_center[i], o.sphere_radius[i]), near));
    for (std::size_t i = 0; i < o.capsule_pose.size(); ++i)
        out.add(intersect(oriented_box(o.capsule_pose[i], {o.capsule_half_length[i], 0, 0}, o.capsule_radius[i]), near));
    return out;
}

}  // namespace qs::cli
