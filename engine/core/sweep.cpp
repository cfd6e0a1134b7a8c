#include "engine/core/sweep.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "engine/core/space.hpp"

namespace qs {

double body_reach(const Bodies& bodies, std::size_t i) {
    const Pose& p = bodies.local[i];
    switch (bodies.kind[i]) {
        case ShapeKind::Sphere: return norm(p.pos) + bodies.radius[i];
        case ShapeKind::Box: return norm(p.pos) + norm(bodies.half[i]);
        case ShapeKind::Capsule: {
            const Vec3 axis = p.rot * Vec3{bodies.half[i].x, 0, 0};  // the segment along local x
            return std::max(norm(p.pos + axis), norm(p.pos - axis)) + bodies.radius[i];
        }
    }
    return 0;
}

SweepBound sweep_bound(const Model& model, const Level& level) {
    const Chain& ch = model.chain;
    const Bodies& bodies = model.bodies;
    const std::size_t links = level.links;
    // In the plane every rotation axis is z, so only a point's distance within the plane counts:
    // a planar box's z half extent (0.5, docs/qs-language.md) would only inflate the bound.
    Bodies flat;
    const Bodies* shapes = &bodies;
    if (model.world == WorldKind::Plane) {
        flat = bodies;
        for (Vec3& h : flat.half) h.z = 0;
        shapes = &flat;
    }
    // far[k]: the farthest any body on frames k..links lies from frame k's origin (-1: none).
    std::vector<double> far(links + 2, -1.0);
    for (std::uint32_t i = level.body_begin; i < level.body_end; ++i) {
        const std::size_t f = bodies.frame[i];
        assert(f <= links);
        far[f] = std::max(far[f], body_reach(*shapes, i));
    }
    for (std::size_t k = links; k-- > 0;) {
        if (far[k + 1] < 0) continue;
        const Pose& offset = k == 0 ? ch.base_next : ch.next[k - 1];  // frame k -> frame k + 1
        far[k] = std::max(far[k], norm(offset.pos) + far[k + 1]);
    }
    SweepBound s;
    s.base = level.base;
    s.base_lever = std::max(0.0, far[0]);
    for (std::size_t j = 1; j <= links; ++j) {
        if (ch.joint_kind[j - 1] == JointKind::Fixed) continue;
        s.joint_lever.push_back(std::max(0.0, far[j]));
        s.wraps.push_back(ch.joint_kind[j - 1] == JointKind::Continuous ? 1 : 0);
    }
    assert(s.joint_lever.size() == level.joint_dofs);
    return s;
}

double sweep(const SweepBound& s, const double* a, const double* b) {
    const auto length = [&](std::size_t n) {
        double sum = 0;
        for (std::size_t k = 0; k < n; ++k) sum += (b[k] - a[k]) * (b[k] - a[k]);
        return std::sqrt(sum);
    };
    double total = 0;
    std::size_t i = 0;
    switch (s.base) {
        case BaseMode::None: break;
        case BaseMode::R2: total = length(2); i = 2; break;
        case BaseMode::SE2: total = length(2) + s.base_lever * std::fabs(wrap_angle(b[2] - a[2])); i = 3; break;
        case BaseMode::R3: total = length(3); i = 3; break;
        case BaseMode::SE3: total = length(3) + s.base_lever * 2 * quat_angle(a + 3, b + 3); i = 7; break;
    }
    for (std::size_t j = 0; j < s.joint_lever.size(); ++j, ++i) {
        const double d = s.wraps[j] ? wrap_angle(b[i] - a[i]) : b[i] - a[i];
        total += s.joint_lever[j] * std::fabs(d);
    }
    return total;
}

}  // namespace qs
