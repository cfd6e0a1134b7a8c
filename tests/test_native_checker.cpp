// The native checker (engine/collision/collision.hpp) against an all-pairs reference: every
// broad phase (scan, masks, cells, grid), the reach test, the planar path, the first-link table,
// batches, contacts and their descriptions.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "engine/collision/collision.hpp"
#include "engine/collision/fcl_checker.hpp"
#include "tests/support/collision_reference.hpp"
#include "tools/scenes/toy_models.hpp"

using namespace qs;
using qs::reference::brute_force_collides;
using qs::toy::random_config;

TEST_CASE("native checker equals brute force on a 5000-obstacle scene") {
    Model m = toy::planar_snake(5, 0.25, {2});
    std::mt19937_64 rng(5);
    // Spread over 24 x 24 so that about half of the configurations (within 8 x 8) collide.
    std::uniform_real_distribution<double> u(-12, 12), s(0.004, 0.025), yaw(-kPi, kPi);
    for (int k = 0; k < 5000; ++k) {
        const Vec3 c{u(rng), u(rng), 0};
        switch (k % 3) {
            case 0: toy::add_box(m, c, {2 * s(rng), 2 * s(rng), 1}, yaw(rng)); break;
            case 1: toy::add_sphere(m, c, s(rng)); break;
            default: toy::add_capsule(m, c, c + Vec3{s(rng), s(rng), 0}, k % 2 ? 0.0 : s(rng)); break;
        }
    }
    NativeChecker checker(m);
    int hits = 0, total = 0;
    std::vector<double> q(m.full_level().stride);
    for (std::size_t level = 0; level < m.levels.size(); ++level)
        for (int k = 0; k < 1000; ++k) {
            random_config(m.levels[level], rng, q.data());
            const bool ref = brute_force_collides(m, level, q.data());
            CHECK(checker.is_free(level, q.data()) == !ref);
            CHECK(checker.find_contact(level, q.data()).has_value() == ref);
            hits += ref;
            ++total;
        }
    CHECK(hits > total / 10);
    CHECK(hits < total * 9 / 10);
}

TEST_CASE("batch: first colliding index, early exit, checks counted") {
    Model m = toy::planar_arm(3, 1.0, 0.1, kPi, {1});
    toy::add_box(m, {0, 2.5, 0}, {1, 1, 1});
    NativeChecker c(m);
    const Level& full = m.full_level();
    // Free (straight along +x), hits (up into the box), free, hits, free.
    const std::vector<double> qs = {0, 0, 0, kPi / 2, 0, 0, 0, 0.5, 0, kPi / 2, 0, 0, -0.3, 0, 0};
    CHECK(c.first_collision(m.levels.size() - 1, qs) == 1);
    CHECK(c.checks() == 2);
    CHECK(c.first_collision(m.levels.size() - 1, std::span(qs).subspan(2 * full.stride)) == 1);
    CHECK(c.checks() == 4);
    CHECK(c.first_collision(m.levels.size() - 1, std::span(qs).subspan(0, full.stride)) == -1);
    CHECK(c.checks() == 5);
    // The one-link level ends below the box.
    const double q1[1] = {kPi / 2};
    CHECK(c.is_free(0, q1));
    const auto contact = c.find_contact(m.levels.size() - 1, qs.data() + full.stride);
    REQUIRE(contact.has_value());
    CHECK_FALSE(contact->self);
    CHECK(describe(m, *contact) == "body l2 hits box box1");
    FclChecker f(m);
    CHECK(f.first_collision(m.levels.size() - 1, qs) == 1);
    CHECK(f.checks() == 2);
    CHECK(f.is_free(0, q1));
    REQUIRE(f.find_contact(m.levels.size() - 1, qs.data() + full.stride).has_value());
}

TEST_CASE("self-collision: a folded arm, described") {
    Model m = toy::planar_arm(4, 1.0, 0.1, kPi, {});
    NativeChecker c(m);
    FclChecker f(m);
    // Fold links 3-4 back over link 1.
    const double folded[4] = {0, 2.9, 2.9, 0};
    const double straight[4] = {0, 0, 0, 0};
    CHECK(c.is_free(0, straight));
    CHECK(f.is_free(0, straight));
    CHECK_FALSE(c.is_free(0, folded));
    CHECK_FALSE(f.is_free(0, folded));
    const auto contact = c.find_contact(0, folded);
    REQUIRE(contact.has_value());
    CHECK(contact->self);
    CHECK(describe(m, *contact) == "body l1 hits body l3 (self-collision)");
}

TEST_CASE("describe names disks, spheres and capsules by their global numbering") {
    Model m = toy::planar_arm(2, 1.0, 0.1, kPi, {});
    toy::add_box(m, {10, 10, 0}, {1, 1, 1});
    toy::add_sphere(m, {1.5, 0, 0}, 0.2);
    toy::add_capsule(m, {0.5, -1, 0}, {0.5, 1, 0}, 0);
    NativeChecker c(m);
    const double q[2] = {0, 0};
    const auto contact = c.find_contact(0, q);
    REQUIRE(contact.has_value());
    CHECK(describe(m, *contact) == "body l1 hits capsule capsule1");
    // In the plane a round obstacle is a disk, as the .qs file calls it; in space a sphere.
    CHECK(describe(m, {false, 1, 1}) == "body l2 hits disk sphere1");
    m.world = WorldKind::Space;
    CHECK(describe(m, {false, 1, 1}) == "body l2 hits sphere sphere1");
}

namespace {

// A few random obstacles (the checker scans them linearly and uses its reach test) near the origin.
void few_obstacles(Model& m, int count, double spread, bool planar, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-spread, spread), s(0.1, 0.6), yaw(-kPi, kPi);
    for (int k = 0; k < count; ++k) {
        const Vec3 c{u(rng), u(rng), planar ? 0.0 : u(rng)};
        switch (k % 3) {
            case 0: toy::add_box(m, c, {2 * s(rng), 2 * s(rng), planar ? 1.0 : 2 * s(rng)}, yaw(rng)); break;
            case 1: toy::add_sphere(m, c, s(rng)); break;
            default: toy::add_capsule(m, c, c + Vec3{s(rng), s(rng), planar ? 0.0 : s(rng)}, k % 2 ? 0.0 : s(rng)); break;
        }
    }
}

void no_self_pairs(Model& m) {
    m.self_pairs = {};
    for (Level& l : m.levels) l.pair_begin = l.pair_end = 0;
}

// Every level of m, native against brute force; returns {colliding, total}.
std::pair<int, int> against_brute_force(Model& m, std::uint64_t seed, bool move_base = false) {
    NativeChecker checker(m);
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> shift(-1, 1);
    int hits = 0, total = 0;
    std::vector<double> q(m.full_level().stride + 1);
    for (std::size_t level = 0; level < m.levels.size(); ++level)
        for (int k = 0; k < 1500; ++k) {
            // A fixed base moved between queries: the checker must not keep a stale reach verdict.
            if (move_base && k % 50 == 0) m.chain.base_pose.pos = {shift(rng), shift(rng), 0};
            random_config(m.levels[level], rng, q.data());
            const bool ref = brute_force_collides(m, level, q.data());
            CHECK(checker.is_free(level, q.data()) == !ref);
            CHECK(checker.find_contact(level, q.data()).has_value() == ref);
            // Twice in a row: the remembered last hit must not change the verdict.
            CHECK(checker.is_free(level, q.data()) == !ref);
            hits += ref;
            ++total;
        }
    return {hits, total};
}

}  // namespace

TEST_CASE("few obstacles (linear scan, reach test) equal brute force, with and without self pairs") {
    for (const bool pairs : {true, false}) {
        Model snake = toy::planar_snake(4, 0.3, {1, 2});
        few_obstacles(snake, 8, 2.0, true, 41);
        if (!pairs) no_self_pairs(snake);
        const auto [sh, st] = against_brute_force(snake, 43);
        CHECK(sh > st / 50);
        CHECK(sh < st * 19 / 20);

        Model arm = toy::planar_arm(5, 0.4, 0.04, kPi, {2, 3});
        few_obstacles(arm, 4, 1.5, true, 47);
        if (!pairs) no_self_pairs(arm);
        const auto [ah, at] = against_brute_force(arm, 53, true);
        CHECK(ah > at / 50);
        CHECK(ah < at * 19 / 20);

        // Between the linear scan's limit and the reach test's: grid plus reach test.
        Model spatial = toy::spatial_snake(4, 0.3, {2});
        few_obstacles(spatial, 20, 1.5, false, 59);
        if (!pairs) no_self_pairs(spatial);
        const auto [ph, pt] = against_brute_force(spatial, 61);
        CHECK(ph > pt / 50);
        CHECK(ph < pt * 19 / 20);
    }
}

TEST_CASE("planar kinematics and tests give the verdicts of the 3D path") {
    // The same scene declared a space world takes the general 3D path throughout.
    const auto compare = [](Model plane, std::uint64_t seed) {
        Model space = plane;
        space.world = WorldKind::Space;
        NativeChecker a(plane), b(space);
        std::mt19937_64 rng(seed);
        int hits = 0, total = 0;
        std::vector<double> q(plane.full_level().stride + 1);
        for (std::size_t level = 0; level < plane.levels.size(); ++level)
            for (int k = 0; k < 3000; ++k) {
                random_config(plane.levels[level], rng, q.data());
                const bool hit = !b.is_free(level, q.data());
                CHECK(a.is_free(level, q.data()) == !hit);
                hits += hit;
                ++total;
            }
        CHECK(hits > total / 50);
        CHECK(hits < total * 49 / 50);
    };
    Model snake = toy::planar_snake(5, 0.3, {1, 3});
    toy::scatter_obstacles(snake, 40, 0.1, 71);
    compare(snake, 73);
    Model few = toy::planar_snake(4, 0.3, {2});
    few_obstacles(few, 8, 2.0, true, 79);
    compare(few, 83);
    Model arm = toy::planar_arm(6, 0.4, 0.04, kPi, {3});
    arm.chain.base_pose.pos = {0.2, -0.1, 0};
    arm.chain.base_pose.rot = rot_z(0.3);
    few_obstacles(arm, 5, 1.5, true, 89);
    compare(arm, 97);
}

TEST_CASE("a fixed base's first-link table says only what the exact tests say") {
    // A well around a turned, offset base, as in robots/planar_arm_*.qs: the first link's end
    // lies deep in a wall for most of its range, which is what the table certifies. Its joint
    // is swept finely, across every cell boundary of the table and just either side of it.
    Model arm = toy::planar_arm(5, 0.4, 0.04, 0.95 * kPi, {1, 3});
    arm.chain.base_pose.pos = {0.05, -0.02, 0};
    arm.chain.base_pose.rot = rot_z(0.3);
    toy::add_box(arm, {-0.55, 0.2, 0}, {0.8, 3.0, 1.0}, 0.3);
    toy::add_box(arm, {0.65, 0.2, 0}, {0.8, 3.0, 1.0}, 0.3);
    toy::add_box(arm, {0.1, 2.4, 0}, {2.0, 0.4, 1.0});
    NativeChecker checker(arm);
    std::mt19937_64 rng(101);
    std::uniform_real_distribution<double> unit(0, 1);
    std::vector<double> q(arm.full_level().stride + 1);
    int hits = 0, total = 0, mismatches = 0;
    const auto check = [&](std::size_t level) {
        const bool ref = brute_force_collides(arm, level, q.data());
        mismatches += checker.is_free(level, q.data()) == ref;
        mismatches += checker.find_contact(level, q.data()).has_value() != ref;
        hits += ref;
        ++total;
    };
    for (std::size_t level = 0; level < arm.levels.size(); ++level) {
        const Level& l = arm.levels[level];
        const double lo = l.lower[0], hi = l.upper[0];
        for (int c = 0; c <= 4096; ++c) {
            const double edge = lo + (hi - lo) * c / 4096;
            for (const double q0 : {std::nextafter(edge, -INFINITY), edge, std::nextafter(edge, INFINITY),
                                    edge + (hi - lo) * unit(rng) / 4096}) {
                random_config(l, rng, q.data());
                q[0] = q0;
                check(level);
            }
        }
    }
    CHECK(mismatches == 0);
    CHECK(hits > total / 2);
    CHECK(hits < total * 19 / 20);
    // The base moved after construction: the table holds for the old pose and must be ignored.
    for (const Vec3 at : {Vec3{0.3, 0, 0}, Vec3{-2, 1, 0}, Vec3{0.05, -0.02, 0}}) {
        arm.chain.base_pose.pos = at;
        arm.chain.base_pose.rot = rot_z(at.x);
        for (int k = 0; k < 4000; ++k) {
            random_config(arm.full_level(), rng, q.data());
            check(arm.levels.size() - 1);
        }
    }
    CHECK(mismatches == 0);
}
