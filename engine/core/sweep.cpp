#include "engine/core/sweep.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "engine/core/space.hpp"

namespace qs {

double body_reach(const Bodies& bodies, std::size_t i, bool planar) {
    const Pose& p = bodies.local[i];
    switch (bodies.kind[i]) {
        case ShapeKind::Sphere: return norm(p.pos) + bodies.radius[i];
        case ShapeKind::Box: {
            Vec3 h = bodies.half[i];
            if (planar) h.z = 0;
            return norm(p.pos) + norm(h);
        }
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
    // In the plane every rotation axis is z, so only a point's distance within the plane counts.
    const bool planar = model.world == WorldKind::Plane;
    // far[k]: the farthest any body on frames k..links lies from frame k's origin (-1: none).
    std::vector<double> far(links + 2, -1.0);
    for (std::uint32_t i = level.body_begin; i < level.body_end; ++i) {
        const std::size_t f = bodies.frame[i];
        assert(f <= links);
        far[f] = std::max(far[f], body_reach(bodies, i, planar));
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

namespace {

// |offset| from frame k to frame k + 1.
double offset_length(const Chain& ch, std::size_t k) { return norm((k == 0 ? ch.base_next : ch.next[k - 1]).pos); }

// The base's translation and turn from a to b, and where the joint coordinates start.
struct BaseMotion {
    double move = 0, turn = 0;
    std::size_t joints = 0;
};

BaseMotion base_motion(BaseMode mode, const double* a, const double* b) {
    const auto length = [&](std::size_t n) {
        double sum = 0;
        for (std::size_t k = 0; k < n; ++k) sum += (b[k] - a[k]) * (b[k] - a[k]);
        return std::sqrt(sum);
    };
    switch (mode) {
        case BaseMode::None: return {};
        case BaseMode::R2: return {length(2), 0, 2};
        case BaseMode::SE2: return {length(2), std::fabs(wrap_angle(b[2] - a[2])), 3};
        case BaseMode::R3: return {length(3), 0, 3};
        case BaseMode::SE3: return {length(3), 2 * quat_angle(a + 3, b + 3), 7};
    }
    return {};
}

}  // namespace

BodySweep body_sweep(const Model& model, const Level& level) {
    const Chain& ch = model.chain;
    const Bodies& bodies = model.bodies;
    const bool planar = model.world == WorldKind::Plane;
    BodySweep s;
    s.base = level.base;
    s.bodies = level.body_end - level.body_begin;
    s.dofs = level.joint_dofs;
    s.base_lever.assign(s.bodies, 0);
    s.joint_lever.assign(s.bodies * s.dofs, 0);
    // coordinate[j]: joint coordinate of link j (1-based), -1 for a fixed joint.
    std::vector<int> coordinate(level.links + 1, -1);
    int c = 0;
    for (std::size_t j = 1; j <= level.links; ++j) {
        if (ch.joint_kind[j - 1] == JointKind::Fixed) continue;
        coordinate[j] = c++;
        s.wraps.push_back(ch.joint_kind[j - 1] == JointKind::Continuous ? 1 : 0);
    }
    for (std::uint32_t i = level.body_begin; i < level.body_end; ++i) {
        const std::size_t k = i - level.body_begin, f = bodies.frame[i];
        // From frame f back to frame 0: lever = the offsets between frame m and f, plus the reach.
        double lever = body_reach(bodies, i, planar);
        for (std::size_t m = f + 1; m-- > 0;) {
            if (m >= 1 && coordinate[m] >= 0) s.joint_lever[k * s.dofs + static_cast<std::size_t>(coordinate[m])] = lever;
            if (m == 0) s.base_lever[k] = lever;
            else lever += offset_length(ch, m - 1);
        }
    }
    return s;
}

void body_sweeps(const BodySweep& s, const double* a, const double* b, double* out) {
    const BaseMotion bm = base_motion(s.base, a, b);
    double dq[64];
    double* d = s.dofs <= 64 ? dq : nullptr;
    std::vector<double> heap;
    if (!d) {
        heap.resize(s.dofs);
        d = heap.data();
    }
    for (std::size_t j = 0; j < s.dofs; ++j) {
        const double v = b[bm.joints + j] - a[bm.joints + j];
        d[j] = std::fabs(s.wraps[j] ? wrap_angle(v) : v);
    }
    for (std::size_t i = 0; i < s.bodies; ++i) {
        double m = bm.move + s.base_lever[i] * bm.turn;
        const double* lever = s.joint_lever.data() + i * s.dofs;
        for (std::size_t j = 0; j < s.dofs; ++j) m += lever[j] * d[j];
        out[i] = m;
    }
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
