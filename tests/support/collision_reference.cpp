#include "tests/support/collision_reference.hpp"

#include <vector>

#include "engine/collision/narrowphase.hpp"
#include "engine/core/kinematics.hpp"

namespace qs::reference {

namespace {

np::Shape sphere(Vec3 c, double r) {
    Pose p;
    p.pos = c;
    return np::make_shape(ShapeKind::Sphere, p, {}, r);
}

}  // namespace

bool brute_force_collides(const Model& m, std::size_t level, const double* q) {
    const Level& l = m.levels[level];
    std::vector<Pose> frames(m.chain.links() + 1), world(l.body_end - l.body_begin);
    body_poses(m, l, q, frames.data(), world.data());
    std::vector<np::Shape> body(m.bodies.size());
    for (std::uint32_t i = l.body_begin; i < l.body_end; ++i)
        body[i] = np::make_shape(m.bodies.kind[i], world[i - l.body_begin], m.bodies.half[i], m.bodies.radius[i]);
    const Obstacles& o = m.obstacles;
    for (std::uint32_t i = l.body_begin; i < l.body_end; ++i) {
        for (std::size_t k = 0; k < o.box_pose.size(); ++k)
            if (np::overlap(body[i], np::make_shape(ShapeKind::Box, o.box_pose[k], o.box_half[k], 0))) return true;
        for (std::size_t k = 0; k < o.sphere_center.size(); ++k)
            if (np::overlap(body[i], sphere(o.sphere_center[k], o.sphere_radius[k]))) return true;
        for (std::size_t k = 0; k < o.capsule_pose.size(); ++k)
            if (np::overlap(body[i], np::make_shape(ShapeKind::Capsule, o.capsule_pose[k],
                                                    {o.capsule_half_length[k], 0, 0}, o.capsule_radius[k])))
                return true;
    }
    for (std::uint32_t k = l.pair_begin; k < l.pair_end; ++k)
        if (np::overlap(body[m.self_pairs.a[k]], body[m.self_pairs.b[k]])) return true;
    return false;
}

}  // namespace qs::reference
