#include "engine/core/kinematics.hpp"

#include <cassert>

namespace qs {

std::size_t joint_offset(BaseMode mode) {
    switch (mode) {
        case BaseMode::None: return 0;
        case BaseMode::R2: return 2;
        case BaseMode::SE2: return 3;
        case BaseMode::R3: return 3;
        case BaseMode::SE3: return 7;
    }
    return 0;
}

namespace {

bool is_identity(const Mat3& r) {
    return r.m[0] == 1 && r.m[1] == 0 && r.m[2] == 0 && r.m[3] == 0 && r.m[4] == 1 && r.m[5] == 0 &&
           r.m[6] == 0 && r.m[7] == 0 && r.m[8] == 1;
}

}  // namespace

LinkStep link_step(const Chain& chain, std::size_t j) {
    LinkStep st;
    st.next = j == 1 ? chain.base_next : chain.next[j - 2];
    st.next_rotates = !is_identity(st.next.rot);
    st.next_sparsity = sparsity(st.next.pos);
    st.coordinate = chain.joint_coordinate[j - 1];
    if (st.coordinate < 0) return st;
    const Vec3 a = chain.joint_axis[j - 1];
    if (a.x == 0 && a.y == 0 && (a.z == 1 || a.z == -1)) st.axis = 2, st.sign = a.z;
    else if (a.x == 0 && a.z == 0 && (a.y == 1 || a.y == -1)) st.axis = 1, st.sign = a.y;
    else if (a.y == 0 && a.z == 0 && (a.x == 1 || a.x == -1)) st.axis = 0, st.sign = a.x;
    else st.axis = 3, st.direction = a;
    return st;
}

std::vector<LinkStep> link_steps(const Chain& chain) {
    std::vector<LinkStep> steps(chain.links());
    for (std::size_t j = 1; j <= chain.links(); ++j) steps[j - 1] = link_step(chain, j);
    return steps;
}

Pose base_frame(const Chain& chain, const Level& level, const double* q) {
    Pose t;
    switch (level.base) {
        case BaseMode::None: t = chain.base_pose; break;
        case BaseMode::R2: t.pos = {q[0], q[1], 0}; break;
        case BaseMode::SE2:
        {
            t.pos = {q[0], q[1], 0};
            double s = 0, c = 1;
            sin_cos(q[2], s, c);
            t.rot = {{c, -s, 0, s, c, 0, 0, 0, 1}};
            break;
        }
        case BaseMode::R3: t.pos = {q[0], q[1], q[2]}; break;
        case BaseMode::SE3: {
            t.pos = {q[0], q[1], q[2]};
            Quat r{q[3], q[4], q[5], q[6]};
            const double n = std::sqrt(r.x * r.x + r.y * r.y + r.z * r.z + r.w * r.w);
            // A zero quaternion is a caller's bug; keep the identity rather than produce NaNs.
            if (n > 0) r = {r.x / n, r.y / n, r.z / n, r.w / n};
            else r = {};
            t.rot = to_matrix(r);
            break;
        }
    }
    return t;
}

void link_frames(const Chain& chain, const Level& level, const double* q, Pose* frames) {
    assert(level.links <= chain.links());
    frames[0] = base_frame(chain, level, q);
    const double* joints = q + joint_offset(level.base);
    for (std::size_t j = 1; j <= level.links; ++j) next_frame(link_step(chain, j), frames[j - 1], joints, frames[j]);
}

void body_poses(const Model& model, const Level& level, const double* q, Pose* frames, Pose* out) {
    link_frames(model.chain, level, q, frames);
    const Bodies& b = model.bodies;
    for (std::uint32_t i = level.body_begin; i < level.body_end; ++i) {
        assert(b.frame[i] <= level.links);
        out[i - level.body_begin] = frames[b.frame[i]] * b.local[i];
    }
}

void body_poses_batch(const Model& model, const Level& level, std::span<const double> configs,
                      std::span<Pose> frames, std::span<Pose> out) {
    const std::size_t n = level.body_end - level.body_begin;
    const std::size_t count = level.stride ? configs.size() / level.stride : 1;
    assert(frames.size() >= std::size_t{level.links} + 1u);
    assert(out.size() >= count * n);
    for (std::size_t c = 0; c < count; ++c)
        body_poses(model, level, configs.data() + c * level.stride, frames.data(), out.data() + c * n);
}

}  // namespace qs
