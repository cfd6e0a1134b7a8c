#pragma once
// How far the robot's bodies can move along an edge: a bound, in world units, on the length of
// the path that any point of any body of a level traces while the configuration goes from a to
// b along the metric's interpolation (engine/core/space.hpp: positions and joints linearly, SE(2)'s
// heading the short way, SO(3) by slerp).
//
// Why it holds. A point p of a body moves with velocity
//   v_base + w_base x (p - o_base) + sum_j dq_j/dt axis_j x (p - o_j),
// o_base the base origin and o_j the origin of joint j's frame, about which the joint turns. So
// |dp/dt| <= |v_base| + |w_base| r_base + sum_j |dq_j/dt| r_j, with r_base (r_j) a bound on the
// distance from o_base (o_j) to any point of the bodies the base (joint j) carries. Every
// interpolation moves each coordinate at a constant rate (slerp turns at a constant rate through
// the whole rotation angle, 2 quat_angle), so integrating over the edge gives
//   sweep(a, b) = |dp| + r_base * turn + sum_j r_j |dq_j|
// and each of n equal parts of the edge at most sweep(a, b) / n. The bounds r are taken over
// every configuration: the distance from a frame's origin to a body k frames on is at most the
// lengths of the k offsets between them plus the body's reach from its own frame's origin.
//
// Edge checking uses it (engine/planner/motion.hpp) so that no body point moves more than a set distance
// between two checked states: a collision that reaches deeper than half that distance into an
// obstacle (or into another body) cannot lie between them unseen.
#include <cstdint>
#include <vector>

#include "engine/core/model.hpp"

namespace qs {

struct SweepBound {
    BaseMode base = BaseMode::None;
    double base_lever = 0;             // r_base: SE(2) and SE(3) levels
    std::vector<double> joint_lever;   // r_j, per joint coordinate of the level
    std::vector<std::uint8_t> wraps;   // per joint coordinate: a continuous joint (short way)
};

// The bound for level `level` of `model` (its own bodies: a quotient carries only what it keeps).
[[nodiscard]] SweepBound sweep_bound(const Model& model, const Level& level);

// The bound on how far any body point of the level moves from a to b (storage coordinates).
[[nodiscard]] double sweep(const SweepBound& s, const double* a, const double* b);

// The same bound for each body of a level on its own: body i moves at most
//   |dp| + base_lever[i] * turn + sum_j lever[i][j] |dq_j|,
// with lever[i][j] = 0 for the joints that do not carry body i. A body near the base moves far
// less than the arm's tip, which is what lets certification (engine/planner/certify.hpp) take
// long steps where the tip is far from everything.
struct BodySweep {
    BaseMode base = BaseMode::None;
    std::size_t bodies = 0, dofs = 0;
    std::vector<double> base_lever;    // per body of the level
    std::vector<double> joint_lever;   // bodies x dofs, row by row
    std::vector<std::uint8_t> wraps;   // per joint coordinate
};

[[nodiscard]] BodySweep body_sweep(const Model& model, const Level& level);

// out[i]: the bound on how far any point of the level's body i moves from a to b.
void body_sweeps(const BodySweep& s, const double* a, const double* b, double* out);

// The farthest any point of body i lies from its frame's origin; `planar`: within the plane
// (a planar box's z half extent, docs/qs-language.md, does not count: every axis is z there).
[[nodiscard]] double body_reach(const Bodies& bodies, std::size_t i, bool planar = false);

}  // namespace qs
