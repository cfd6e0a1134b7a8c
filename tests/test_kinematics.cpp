#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <cmath>
#include <algorithm>
#include <random>
#include <vector>

#include "engine/core/kinematics.hpp"
#include "tools/scenes/toy_models.hpp"

using namespace qs;

namespace {

void check_vec(Vec3 a, Vec3 b, double tol = 1e-12) {
    CHECK(std::fabs(a.x - b.x) <= tol);
    CHECK(std::fabs(a.y - b.y) <= tol);
    CHECK(std::fabs(a.z - b.z) <= tol);
}

// The world position of body i's local point p.
Vec3 body_point(const Model& m, const Level& l, const double* q, std::uint32_t i, Vec3 p) {
    std::vector<Pose> frames(l.links + 1u), out(l.body_end - l.body_begin);
    body_poses(m, l, q, frames.data(), out.data());
    return out[i - l.body_begin] * p;
}

// A capsule body's two end points in the world.
std::pair<Vec3, Vec3> capsule_ends(const Model& m, const Level& l, const double* q, std::uint32_t i) {
    const double h = m.bodies.half[i].x;
    return {body_point(m, l, q, i, {-h, 0, 0}), body_point(m, l, q, i, {h, 0, 0})};
}

}  // namespace

TEST_CASE("planar arm: link frames and the tip of a bent arm") {
    const Model m = toy::planar_arm(3, 1.0, 0.1, kPi, {});
    const Level& l = m.full_level();
    const double q[3] = {kPi / 2, -kPi / 2, kPi / 2};
    std::vector<Pose> f(4);
    link_frames(m.chain, l, q, f.data());
    check_vec(f[0].pos, {0, 0, 0});
    check_vec(f[1].pos, {0, 0, 0});
    check_vec(f[2].pos, {0, 1, 0});
    check_vec(f[3].pos, {1, 1, 0});
    check_vec(column(f[3].rot, 0), {0, 1, 0});
    const auto [a, b] = capsule_ends(m, l, q, 2);
    check_vec(a, {1, 1, 0});
    check_vec(b, {1, 2, 0});
    const auto [a0, b0] = capsule_ends(m, l, q, 0);
    check_vec(a0, {0, 0, 0});
    check_vec(b0, {0, 1, 0});
}

TEST_CASE("a smaller level places only its own bodies") {
    const Model m = toy::planar_arm(4, 0.5, 0.05, kPi, {2});
    const Level& l = m.levels[0];
    REQUIRE(l.links == 2);
    REQUIRE(l.body_end == 2);
    REQUIRE(l.stride == 2);
    const double q[2] = {kPi, 0};
    const auto [a, b] = capsule_ends(m, l, q, 1);
    check_vec(a, {-0.5, 0, 0});
    check_vec(b, {-1.0, 0, 0});
}

TEST_CASE("SE2 base: position, heading, base_next") {
    const Model m = toy::planar_snake(2, 0.5, {});
    const Level& l = m.full_level();
    REQUIRE(l.base == BaseMode::SE2);
    const double q[5] = {1, 2, kPi / 2, kPi / 2, 0};
    check_vec(body_point(m, l, q, 0, {}), {1, 2, 0});
    // Link 1 starts at base * (0.1, 0, 0) and turns a further quarter turn.
    const auto [a, b] = capsule_ends(m, l, q, 1);
    check_vec(a, {1, 2.1, 0});
    check_vec(b, {0.5, 2.1, 0});
    const auto [c, d] = capsule_ends(m, l, q, 2);
    check_vec(c, {0.5, 2.1, 0});
    check_vec(d, {0.0, 2.1, 0});
}

TEST_CASE("R2 position level places its disk only") {
    const Model m = toy::planar_snake(2, 0.5, {});
    const Level& l = m.levels[0];
    REQUIRE(l.base == BaseMode::R2);
    REQUIRE(l.body_end - l.body_begin == 1);
    const double q[2] = {-1.5, 0.25};
    check_vec(body_point(m, l, q, l.body_begin, {}), {-1.5, 0.25, 0});
}

TEST_CASE("SE3 base: quaternion (normalised) then joints about z and y") {
    const Model m = toy::spatial_snake(2, 0.5, {});
    const Level& l = m.full_level();
    REQUIRE(l.base == BaseMode::SE3);
    const double s = std::sqrt(0.5);
    // A quarter turn about x, given unnormalised (times 3).
    const double q[9] = {1, 2, 3, 3 * s, 0, 0, 3 * s, kPi / 2, kPi / 2};
    check_vec(body_point(m, l, q, 0, {}), {1, 2, 3});
    // Link 1: base_next (0.12, 0, 0) rotated by Rx(90) stays on x; its z joint turns local x to y,
    // which Rx(90) maps to world z.
    const auto [a, b] = capsule_ends(m, l, q, 1);
    check_vec(a, {1.12, 2, 3});
    check_vec(b, {1.12, 2, 3.5});
    // Link 2: a further quarter turn about the y axis of link 1's frame: Rx Rz Ry x = Rx Rz (0,0,-1) = (0,1,0).
    const auto [c, d] = capsule_ends(m, l, q, 2);
    check_vec(c, {1.12, 2, 3.5});
    check_vec(d, {1.12, 2.5, 3.5});
}

TEST_CASE("R3 position level") {
    const Model m = toy::spatial_snake(2, 0.5, {});
    const Level& l = m.levels[0];
    REQUIRE(l.base == BaseMode::R3);
    const double q[3] = {0.5, -0.5, 2};
    check_vec(body_point(m, l, q, l.body_begin, {}), {0.5, -0.5, 2});
}

TEST_CASE("spatial arm: stacked joints, zero-length links, fixed base pose") {
    Model m = toy::spatial_arm7({});
    const Level& l = m.full_level();
    double q[7] = {0, 0, 0, 0, 0, 0, 0};
    // Straight up: the last capsule ends at 0.36 + 0.42 + 0.40 + 0.126.
    const std::uint32_t last = l.body_end - 1;
    check_vec(capsule_ends(m, l, q, last).second, {0, 0, 1.306});
    // Joint 2 (about y) a quarter turn: everything above it lies along +x at height 0.36.
    q[1] = kPi / 2;
    check_vec(capsule_ends(m, l, q, last).second, {0.946, 0, 0.36}, 1e-12);
    // A fixed base pose moves the whole robot.
    m.chain.base_pose.pos = {1, 0, 0};
    m.chain.base_pose.rot = rot_z(kPi / 2);
    check_vec(capsule_ends(m, l, q, last).second, {1, 0.946, 0.36}, 1e-12);
}

TEST_CASE("fixed joints take no coordinate; next rotations apply") {
    Model m = toy::planar_arm(3, 1.0, 0.1, kPi, {});
    m.levels.clear();
    m.self_pairs = {};
    m.problem.sequences.clear();
    m.chain.joint_kind[1] = JointKind::Fixed;
    m.chain.joint_coordinate = {0, -1, 1};
    // Link 1 -> joint 2 turns a quarter turn about z on top of the offset.
    m.chain.next[0].rot = rot_z(kPi / 2);
    toy::add_full_level(m);
    const Level& l = m.full_level();
    REQUIRE(l.stride == 2);
    const double q[2] = {0, -kPi / 2};
    // Link 2 (fixed) starts at (1,0) pointing +y; link 3 starts at (1,1) and turns back to +x.
    check_vec(capsule_ends(m, l, q, 1).first, {1, 0, 0});
    check_vec(capsule_ends(m, l, q, 1).second, {1, 1, 0});
    check_vec(capsule_ends(m, l, q, 2).first, {1, 1, 0});
    check_vec(capsule_ends(m, l, q, 2).second, {2, 1, 0});
}

TEST_CASE("batch of configurations equals one at a time") {
    const Model m = toy::spatial_snake(4, 0.3, {});
    const Level& l = m.full_level();
    const std::size_t n = l.body_end - l.body_begin;
    std::vector<double> qs;
    for (int c = 0; c < 3; ++c) {
        const double z[11] = {0.1 * c, 0.2, -0.3, 0.1, 0.2 * c, 0.3, 0.9, 0.5, -0.4 * c, 0.3, 1.0};
        qs.insert(qs.end(), z, z + 11);
    }
    REQUIRE(qs.size() == 3u * l.stride);
    std::vector<Pose> frames(l.links + 1u), batch(3 * n), one(n);
    body_poses_batch(m, l, qs, frames, batch);
    for (std::size_t c = 0; c < 3; ++c) {
        body_poses(m, l, qs.data() + c * l.stride, frames.data(), one.data());
        for (std::size_t i = 0; i < n; ++i) {
            check_vec(batch[c * n + i].pos, one[i].pos, 0);
            for (int k = 0; k < 9; ++k) CHECK(batch[c * n + i].rot.m[k] == one[i].rot.m[k]);
        }
    }
}

TEST_CASE("sin_cos is within 2 ulp of the library over the joint range and beyond") {
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> u(-4 * kPi, 4 * kPi);
    double worst = 0;
    for (int k = 0; k < 200000; ++k) {
        const double a = k < 16 ? (k - 8) * kPi / 2 : u(rng);
        double s = 0, c = 0;
        sin_cos(a, s, c);
        worst = std::max({worst, std::fabs(s - std::sin(a)), std::fabs(c - std::cos(a))});
    }
    CHECK(worst <= 4.5e-16);
    double s = 0, c = 0;
    sin_cos(100.0, s, c);  // outside the fast range
    CHECK(s == std::sin(100.0));
    CHECK(c == std::cos(100.0));
    sin_cos(0.0, s, c);
    CHECK(s == 0.0);
    CHECK(c == 1.0);
}

TEST_CASE("sparse rotation: the full product's values for vectors on one axis or zero") {
    std::mt19937_64 rng(7);
    std::normal_distribution<double> n;
    for (int k = 0; k < 2000; ++k) {
        Quat q{n(rng), n(rng), n(rng), n(rng)};
        const double l = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
        const Mat3 r = to_matrix({q.x / l, q.y / l, q.z / l, q.w / l});
        const double d = n(rng);
        const Vec3 vs[5] = {{d, 0, 0}, {0, d, 0}, {0, 0, d}, {0, 0, 0}, {d, n(rng), 0}};
        const std::int8_t kinds[5] = {0, 1, 2, 3, -1};
        for (int i = 0; i < 5; ++i) {
            CHECK(sparsity(vs[i]) == kinds[i]);
            const Vec3 got = rotate_sparse(r, vs[i], sparsity(vs[i])), want = r * vs[i];
            // Equal as values (== treats the zeros' signs alike), so every later test agrees.
            CHECK(got.x == want.x);
            CHECK(got.y == want.y);
            CHECK(got.z == want.z);
        }
    }
}
