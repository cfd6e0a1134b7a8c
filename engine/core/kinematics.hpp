#pragma once
// Forward kinematics of a level: configuration -> world poses of the level's links and bodies.
// Level semantics are those of engine/core/model.hpp: the base mode sets the base frame (or the
// chain's fixed base pose), then T_j = T_{j-1} * next_{j-1} * R(axis_j, q_j) for the kept links.
#include <cmath>
#include <cstddef>
#include <span>
#include <vector>

#include "engine/core/model.hpp"

namespace qs {

// The base frame a configuration of `level` puts the robot in. SE3 quaternions are normalised.
[[nodiscard]] Pose base_frame(const Chain& chain, const Level& level, const double* q);

// Where the joint coordinates start in a configuration: the size of its base part.
[[nodiscard]] std::size_t joint_offset(BaseMode mode);

// Which coordinates of v can be non-zero: 0, 1, 2 only that one, 3 none, -1 any. Link offsets
// and body end points usually lie on one axis of their frame.
[[nodiscard]] inline std::int8_t sparsity(Vec3 v) {
    const int n = (v.x != 0) + (v.y != 0) + (v.z != 0);
    if (n == 0) return 3;
    if (n > 1) return -1;
    return static_cast<std::int8_t>(v.x != 0 ? 0 : (v.y != 0 ? 1 : 2));
}

// r * v for v of that sparsity: the full product's value (the dropped terms are products with
// exact zeros; at most the sign of a zero result differs), in a third of the operations.
[[gnu::always_inline]] inline Vec3 rotate_sparse(const Mat3& r, Vec3 v, std::int8_t kind) {
    switch (kind) {
        case 0: return {r.m[0] * v.x, r.m[3] * v.x, r.m[6] * v.x};
        case 1: return {r.m[1] * v.y, r.m[4] * v.y, r.m[7] * v.y};
        case 2: return {r.m[2] * v.z, r.m[5] * v.z, r.m[8] * v.z};
        case 3: return {0, 0, 0};
        default: return r * v;
    }
}

// One link's step, precomputed from the chain: T_j = T_{j-1} * next_{j-1} * R(axis_j, q_j).
// Rotations about a coordinate axis (the usual case) touch two columns only.
struct LinkStep {
    Pose next;                 // next_{j-1} (base_next for link 1)
    bool next_rotates = false; // next.rot is not the identity
    std::int8_t next_sparsity = -1;  // sparsity(next.pos)
    std::int8_t axis = -1;     // 0, 1, 2: about +-x, +-y, +-z; 3: a general axis; -1: fixed joint
    double sign = 1;           // for axis 0..2
    Vec3 direction;            // for axis 3
    std::int16_t coordinate = -1;
};

[[nodiscard]] LinkStep link_step(const Chain& chain, std::size_t j);
[[nodiscard]] std::vector<LinkStep> link_steps(const Chain& chain);

// sin and cos of an angle in [-4 pi, 4 pi] (outside it: std::sin, std::cos), within 2 ulp of the
// exact values; several times cheaper than the library's sincos, which dominated the kinematics.
// Inline (like next_frame) because the collision checker calls it once per joint per query.
[[gnu::always_inline]] inline void sin_cos(double angle, double& s, double& c) {
    constexpr double kLimit = 4 * 3.141592653589793;
    if (!(angle >= -kLimit && angle <= kLimit)) [[unlikely]] {
        s = std::sin(angle);
        c = std::cos(angle);
        return;
    }
    // angle = k pi/2 + r, |r| <= pi/4; pi/2 split in two parts so that k * hi is exact.
    constexpr double kTwoOverPi = 0.63661977236758134308;
    constexpr double kHalfPiHi = 1.57079632673412561417;    // 33 significant bits
    constexpr double kHalfPiLo = 6.07710050650619224932e-11;  // pi/2 - kHalfPiHi
    // Adding and subtracting 1.5 * 2^52 rounds to the nearest integer, ties to even: nearbyint's
    // result in the default rounding mode (|k| <= 8 here), without the library call.
    constexpr double kRound = 6755399441055744.0;
    const double k = (angle * kTwoOverPi + kRound) - kRound;
    const double r = (angle - k * kHalfPiHi) - k * kHalfPiLo;
    const double r2 = r * r;
    // Taylor series to r^15 and r^16: the remainder is below 5e-17 on [-pi/4, pi/4].
    const double sr = r + r * r2 * (-1.0 / 6 + r2 * (1.0 / 120 + r2 * (-1.0 / 5040 + r2 * (1.0 / 362880 +
                      r2 * (-1.0 / 39916800 + r2 * (1.0 / 6227020800 + r2 * (-1.0 / 1307674368000)))))));
    const double cr = 1 + r2 * (-0.5 + r2 * (1.0 / 24 + r2 * (-1.0 / 720 + r2 * (1.0 / 40320 + r2 * (-1.0 / 3628800 +
                      r2 * (1.0 / 479001600 + r2 * (-1.0 / 87178291200 + r2 * (1.0 / 20922789888000))))))));
    // Branch-free quadrant selection: random joint angles make a switch unpredictable.
    const int quadrant = static_cast<int>(k) & 3;
    const double a = (quadrant & 1) ? cr : sr, b = (quadrant & 1) ? sr : cr;
    s = (quadrant & 2) ? -a : a;
    c = (quadrant == 1 || quadrant == 2) ? -b : b;
}

namespace detail {
// m <- m * R(e_K, angle): columns U = K+1, V = K+2 (cyclic) turn by the angle.
// out <- p * R(e_K, angle) (out may be p).
template <int K>
[[gnu::always_inline]] inline void rotate_columns(const Mat3& p, Mat3& out, double angle) {
    constexpr int u = (K + 1) % 3, v = (K + 2) % 3;
    double s = 0, c = 1;
    sin_cos(angle, s, c);
    for (int i = 0; i < 3; ++i) {
        const double a = p.m[3 * i + u], b = p.m[3 * i + v];
        out.m[3 * i + K] = p.m[3 * i + K];
        out.m[3 * i + u] = c * a + s * b;
        out.m[3 * i + v] = c * b - s * a;
    }
}
}  // namespace detail

// Frame of link j from frame j - 1 and the joint coordinates (the configuration after its base).
[[gnu::always_inline]] inline void next_frame(const LinkStep& st, const Pose& previous, const double* joints, Pose& out) {
    out.pos = rotate_sparse(previous.rot, st.next.pos, st.next_sparsity) + previous.pos;
    if (st.next_rotates) out.rot = previous.rot * st.next.rot;
    // Without a `next` rotation the joint turns the previous frame's columns straight into out.
    const Mat3& from = st.next_rotates ? out.rot : previous.rot;
    if (st.axis < 0) {
        if (!st.next_rotates) out.rot = previous.rot;
        return;
    }
    const double q = joints[st.coordinate];
    switch (st.axis) {
        case 0: detail::rotate_columns<0>(from, out.rot, st.sign * q); break;
        case 1: detail::rotate_columns<1>(from, out.rot, st.sign * q); break;
        case 2: detail::rotate_columns<2>(from, out.rot, st.sign * q); break;
        default: out.rot = from * axis_angle(st.direction, q); break;
    }
}

// The base frame's origin alone (no trigonometry): what the checker's reach test needs first.
[[nodiscard]] inline Vec3 base_position(const Chain& chain, BaseMode mode, const double* q) {
    switch (mode) {
        case BaseMode::None: return chain.base_pose.pos;
        case BaseMode::R2:
        case BaseMode::SE2: return {q[0], q[1], 0};
        case BaseMode::R3:
        case BaseMode::SE3: return {q[0], q[1], q[2]};
    }
    return {};
}

// Frames 0..level.links (0 the base, j link j) of one configuration; `frames` holds links + 1.
void link_frames(const Chain& chain, const Level& level, const double* q, Pose* frames);

// World poses of the level's bodies [body_begin, body_end) for one configuration:
// out[i - body_begin] = T_frame(i) * local_i. `frames` is scratch of level.links + 1 poses.
void body_poses(const Model& model, const Level& level, const double* q, Pose* frames, Pose* out);

// A batch: configurations back to back (level stride each); for configuration c the bodies land
// in out[c * n + (i - body_begin)], n = body_end - body_begin. `frames` as above.
void body_poses_batch(const Model& model, const Level& level, std::span<const double> configs,
                      std::span<Pose> frames, std::span<Pose> out);

}  // namespace qs
