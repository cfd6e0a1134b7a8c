#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "engine/collision/broadphase.hpp"
#include "engine/collision/collision.hpp"
#include "engine/collision/fcl_checker.hpp"
#include "engine/core/kinematics.hpp"
#include "engine/collision/narrowphase.hpp"
#include "engine/collision/self_pairs.hpp"
#include "tests/support/bvh.hpp"
#include "tools/scenes/toy_models.hpp"

using namespace qs;

namespace {

np::Shape sphere(Vec3 c, double r) {
    Pose p;
    p.pos = c;
    return np::make_shape(ShapeKind::Sphere, p, {}, r);
}

// A capsule from a to b.
np::Shape capsule(Vec3 a, Vec3 b, double r) {
    np::Shape s;
    s.kind = ShapeKind::Capsule;
    s.a = a;
    s.b = b;
    s.radius = r;
    s.pose.pos = 0.5 * (a + b);
    return s;
}

np::Shape box(Vec3 c, Vec3 half, const Mat3& rot = {}) {
    Pose p;
    p.pos = c;
    p.rot = rot;
    return np::make_shape(ShapeKind::Box, p, half, 0);
}

bool both_ways(const np::Shape& a, const np::Shape& b) {
    const bool x = np::overlap(a, b), y = np::overlap(b, a);
    CHECK(x == y);
    return x;
}

Mat3 random_rotation(std::mt19937_64& rng) {
    std::normal_distribution<double> n;
    Quat q{n(rng), n(rng), n(rng), n(rng)};
    const double l = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
    return to_matrix({q.x / l, q.y / l, q.z / l, q.w / l});
}

// A box pose at a random place in [-2, 2]^3, turned at random.
Pose random_pose(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> u(-2, 2);
    Pose p;
    p.pos = {u(rng), u(rng), u(rng)};
    p.rot = random_rotation(rng);
    return p;
}

// Reference: minimise the convex squared distance along the segment by golden-section search.
double segment_box_reference(Vec3 a, Vec3 b, const Pose& box_pose, Vec3 h) {
    const auto f = [&](double t) { return np::point_box_sq(a + t * (b - a), box_pose, h); };
    double lo = 0, hi = 1;
    const double g = (std::sqrt(5.0) - 1) / 2;
    for (int i = 0; i < 200; ++i) {
        const double m1 = hi - g * (hi - lo), m2 = lo + g * (hi - lo);
        if (f(m1) < f(m2)) hi = m2;
        else lo = m1;
    }
    return std::min({f(0), f(1), f(0.5 * (lo + hi))});
}

}  // namespace

TEST_CASE("sphere-sphere: touching, separated, penetrating") {
    CHECK(both_ways(sphere({0, 0, 0}, 1), sphere({3, 0, 0}, 2)));
    CHECK_FALSE(both_ways(sphere({0, 0, 0}, 1), sphere({3.000001, 0, 0}, 2)));
    CHECK(both_ways(sphere({0, 0, 0}, 1), sphere({0.5, 0.5, 0}, 0.1)));
    CHECK(both_ways(sphere({0, 0, 0}, 0), sphere({0, 0, 0}, 0)));
}

TEST_CASE("sphere-capsule: side, cap, degenerate capsule") {
    const np::Shape c = capsule({-1, 0, 0}, {1, 0, 0}, 0.5);
    CHECK(both_ways(c, sphere({0, 1.5, 0}, 1)));
    CHECK_FALSE(both_ways(c, sphere({0, 1.5 + 1e-9, 0}, 1)));
    CHECK(both_ways(c, sphere({2, 0, 0}, 0.5)));
    CHECK_FALSE(both_ways(c, sphere({2 + 1e-9, 0, 0}, 0.5)));
    CHECK(both_ways(c, sphere({0.3, 0.1, 0}, 0.01)));
    const np::Shape point = capsule({1, 1, 1}, {1, 1, 1}, 0.5);
    CHECK(both_ways(point, sphere({1, 4, 5}, 4.5)));
    CHECK_FALSE(both_ways(point, sphere({1, 4, 5}, 4.49)));
}

TEST_CASE("sphere-box: faces, corners, inside") {
    const np::Shape b = box({0, 0, 0}, {1, 1, 1});
    CHECK(both_ways(b, sphere({2, 0, 0}, 1)));
    CHECK_FALSE(both_ways(b, sphere({2 + 1e-9, 0, 0}, 1)));
    CHECK(both_ways(b, sphere({4, 5, 0}, 5)));      // corner edge (1,1,z): a 3-4-5 triangle
    CHECK_FALSE(both_ways(b, sphere({4, 5, 0}, 4.999999)));
    CHECK(both_ways(b, sphere({0.2, 0.3, -0.4}, 0)));  // a point inside
    const np::Shape r = box({0, 0, 0}, {1, 2, 0.5}, rot_z(kPi / 2));
    CHECK(both_ways(r, sphere({2.5, 0, 0}, 0.5 + 1e-12)));
    CHECK_FALSE(both_ways(r, sphere({2.5, 0, 0}, 0.49)));
}

TEST_CASE("capsule-capsule: crossing, parallel, collinear, degenerate, radius 0") {
    CHECK(both_ways(capsule({-1, 0, 0}, {1, 0, 0}, 0.5), capsule({0, -1, 1}, {0, 1, 1}, 0.5)));
    CHECK_FALSE(both_ways(capsule({-1, 0, 0}, {1, 0, 0}, 0.5), capsule({0, -1, 1}, {0, 1, 1}, 0.499)));
    // Parallel, overlapping in projection.
    CHECK(both_ways(capsule({0, 0, 0}, {2, 0, 0}, 0.5), capsule({1, 1, 0}, {3, 1, 0}, 0.5)));
    CHECK_FALSE(both_ways(capsule({0, 0, 0}, {2, 0, 0}, 0.5), capsule({1, 1 + 1e-9, 0}, {3, 1 + 1e-9, 0}, 0.5)));
    // Parallel, end to end diagonally: distance between (2,0) and (5,4) is 5.
    CHECK(both_ways(capsule({0, 0, 0}, {2, 0, 0}, 2), capsule({5, 4, 0}, {9, 4, 0}, 3)));
    CHECK_FALSE(both_ways(capsule({0, 0, 0}, {2, 0, 0}, 2), capsule({5, 4, 0}, {9, 4, 0}, 2.999)));
    // Collinear with a gap of 1; reversed direction.
    CHECK(both_ways(capsule({0, 0, 0}, {1, 0, 0}, 0.5), capsule({3, 0, 0}, {2, 0, 0}, 0.5)));
    CHECK_FALSE(both_ways(capsule({0, 0, 0}, {1, 0, 0}, 0.5), capsule({3, 0, 0}, {2, 0, 0}, 0.49)));
    // Segments of radius 0 that cross, and that miss.
    CHECK(both_ways(capsule({-1, 0, 0}, {1, 0, 0}, 0), capsule({0, -1, 0}, {0, 1, 0}, 0)));
    CHECK(both_ways(capsule({-1, -1, 0}, {1, 1, 0}, 0), capsule({-1, 1, 0}, {1, -1, 0}, 0)));
    CHECK_FALSE(both_ways(capsule({-1, 0, 0}, {1, 0, 0}, 0), capsule({0, -1, 1e-9}, {0, 1, 1e-9}, 0)));
    // T junction: one segment ends on the other.
    CHECK(both_ways(capsule({-1, 0, 0}, {1, 0, 0}, 0), capsule({0, 0, 0}, {0, 1, 0}, 0)));
    // Both degenerate.
    CHECK(both_ways(capsule({0, 0, 0}, {0, 0, 0}, 1), capsule({0, 0, 2}, {0, 0, 2}, 1)));
    CHECK_FALSE(both_ways(capsule({0, 0, 0}, {0, 0, 0}, 1), capsule({0, 0, 2}, {0, 0, 2}, 0.999)));
    // Nearly parallel, tilted by 1e-12: distance 1 at the near end.
    CHECK(both_ways(capsule({0, 0, 0}, {10, 0, 0}, 0.5), capsule({0, 1, 0}, {10, 1 + 1e-12, 0}, 0.5)));
    CHECK_FALSE(both_ways(capsule({0, 0, 0}, {10, 0, 0}, 0.5), capsule({0, 1 + 1e-9, 0}, {10, 1 + 2e-9, 0}, 0.5)));
}

TEST_CASE("segment-segment distance matches a fine search on random pairs") {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int k = 0; k < 2000; ++k) {
        const Vec3 a0{u(rng), u(rng), u(rng)}, a1{u(rng), u(rng), u(rng)};
        Vec3 b0{u(rng), u(rng), u(rng)}, b1{u(rng), u(rng), u(rng)};
        if (k % 4 == 0) b1 = b0 + 0.7 * (a1 - a0);  // parallel pairs
        const double d = np::segment_segment_sq(a0, a1, b0, b1);
        // For each s the best t is a point-segment distance, convex in s: golden search.
        const auto f = [&](double s) { return np::point_segment_sq(a0 + s * (a1 - a0), b0, b1); };
        double lo = 0, hi = 1;
        const double g = (std::sqrt(5.0) - 1) / 2;
        for (int i = 0; i < 200; ++i) {
            const double m1 = hi - g * (hi - lo), m2 = lo + g * (hi - lo);
            if (f(m1) < f(m2)) hi = m2;
            else lo = m1;
        }
        const double ref = std::min({f(0), f(1), f(0.5 * (lo + hi))});
        CHECK(d <= ref + 1e-12);
        CHECK(d >= ref - 1e-9);
    }
}

TEST_CASE("capsule-box: edges, corners, faces, inside, radius 0") {
    const np::Shape b = box({0, 0, 0}, {1, 1, 1});
    CHECK(both_ways(b, capsule({-3, 2, 0}, {3, 2, 0}, 1)));
    CHECK_FALSE(both_ways(b, capsule({-3, 2, 0}, {3, 2, 0}, 0.999999)));
    // Passes over the box's vertical edge (1,1,z) at height 2: distance 1 to the top face corner.
    CHECK(both_ways(b, capsule({2, 0, 2}, {0, 2, 2}, 1)));
    CHECK_FALSE(both_ways(b, capsule({2, 0, 2}, {0, 2, 2}, 0.999)));
    // Skew past an edge: the closest point is interior to the segment and to the edge.
    CHECK(both_ways(b, capsule({4, -1, 0}, {-1, 4, 0}, std::sqrt(0.5) * 1.0000001)));
    CHECK_FALSE(both_ways(b, capsule({4, -1, 0}, {-1, 4, 0}, std::sqrt(0.5) * 0.9999999)));
    // Radius-0 segment lying on a face, through the box, and wholly inside.
    CHECK(both_ways(b, capsule({1, -5, 0}, {1, 5, 0}, 0)));
    CHECK_FALSE(both_ways(b, capsule({1 + 1e-12, -5, 0}, {1 + 1e-12, 5, 0}, 0)));
    CHECK(both_ways(b, capsule({-5, 0.3, 0.2}, {5, 0.3, 0.2}, 0)));
    CHECK(both_ways(b, capsule({-0.5, 0.3, 0.2}, {0.5, 0.1, 0.2}, 0)));
    // Degenerate capsule (a sphere) near a corner.
    CHECK(both_ways(b, capsule({2, 2, 2}, {2, 2, 2}, std::sqrt(3.0) + 1e-12)));
    CHECK_FALSE(both_ways(b, capsule({2, 2, 2}, {2, 2, 2}, std::sqrt(3.0) - 1e-9)));
    // A rotated box.
    const np::Shape r = box({1, 1, 0}, {2, 0.5, 0.5}, rot_z(kPi / 4));
    CHECK(both_ways(r, capsule({1, 1, -3}, {1, 1, 3}, 0)));
    // Just outside and just inside the face whose normal is the box's local -y.
    const double off = 0.5 * std::sqrt(0.5);
    CHECK_FALSE(both_ways(r, capsule({1 + off + 1e-6, 1 - off - 1e-6, -3}, {1 + off + 1e-6, 1 - off - 1e-6, 3}, 0)));
    CHECK(both_ways(r, capsule({1 + off - 1e-6, 1 - off + 1e-6, -3}, {1 + off - 1e-6, 1 - off + 1e-6, 3}, 0)));
}

TEST_CASE("segment-box distance matches a fine search on random pairs") {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-2, 2), h(0.05, 1);
    for (int k = 0; k < 3000; ++k) {
        const Pose p = random_pose(rng);
        const Vec3 half{h(rng), h(rng), h(rng)};
        const Vec3 a{u(rng), u(rng), u(rng)};
        Vec3 b{u(rng), u(rng), u(rng)};
        if (k % 5 == 0) b = a;
        const double d = np::segment_box_sq(a, b, p, half);
        const double ref = segment_box_reference(a, b, p, half);
        CHECK(d <= ref + 1e-12);
        CHECK(d >= ref - 1e-9);
    }
}

TEST_CASE("signed distance: outside as the distance, inside as minus the depth, for every kind") {
    const np::Shape b = box({1, 0, 0}, {0.5, 0.25, 0.1});
    CHECK(np::signed_distance(b, {1, 0, 0}) == doctest::Approx(-0.1));          // the centre: the thinnest half
    CHECK(np::signed_distance(b, {1.4, 0, 0}) == doctest::Approx(-0.1));        // nearer the z faces still
    CHECK(np::signed_distance(b, {1.45, 0.2, 0}) == doctest::Approx(-0.05));    // nearest the x and y faces
    CHECK(np::signed_distance(b, {2, 0, 0}) == doctest::Approx(0.5));           // beyond a face
    CHECK(np::signed_distance(b, {2, 1.25, 0.1}) == doctest::Approx(std::sqrt(0.5 * 0.5 + 1.0)));  // beyond an edge
    const double s45 = std::sqrt(0.5);
    const np::Shape turned = box({0, 0, 0}, {1, 0.1, 0.1}, to_matrix(Quat{0, 0, std::sin(kPi / 8), std::cos(kPi / 8)}));
    CHECK(np::signed_distance(turned, {0.5 * s45, 0.5 * s45, 0}) == doctest::Approx(-0.1));  // on the turned box's axis
    CHECK(np::signed_distance(turned, {s45, s45, 0}) == doctest::Approx(0).epsilon(1e-12));     // its end face
    CHECK(np::signed_distance(turned, {-s45, s45, 0}) == doctest::Approx(0.9));
    CHECK(np::signed_distance(sphere({0, 0, 1}, 0.5), {0, 0, 0}) == doctest::Approx(0.5));
    CHECK(np::signed_distance(sphere({0, 0, 1}, 0.5), {0, 0, 1.25}) == doctest::Approx(-0.25));
    const np::Shape c = capsule({0, 0, 0}, {2, 0, 0}, 0.3);
    CHECK(np::signed_distance(c, {1, 1, 0}) == doctest::Approx(0.7));
    CHECK(np::signed_distance(c, {-1, 0, 0}) == doctest::Approx(0.7));         // past an end
    CHECK(np::signed_distance(c, {1.5, 0.1, 0}) == doctest::Approx(-0.2));
    // On random points and boxes: |sd| is the exact distance outside, and the depth is the least
    // distance to a face inside.
    std::mt19937_64 rng(29);
    std::uniform_real_distribution<double> u(-2, 2), h(0.05, 1);
    for (int k = 0; k < 2000; ++k) {
        const Pose p = random_pose(rng);
        const Vec3 half{h(rng), h(rng), h(rng)};
        const np::Shape r = np::make_shape(ShapeKind::Box, p, half, 0);
        const Vec3 q{u(rng), u(rng), u(rng)};
        const double d = np::signed_distance(r, q);
        const double out2 = np::point_box_sq(q, p, half);
        if (out2 > 0) {
            CHECK(d == doctest::Approx(std::sqrt(out2)).epsilon(1e-12));
        } else {
            const Vec3 l = np::to_local(p, q);
            const double depth = std::min({half.x - std::fabs(l.x), half.y - std::fabs(l.y), half.z - std::fabs(l.z)});
            CHECK(d == doctest::Approx(-depth).epsilon(1e-12));
        }
    }
}

TEST_CASE("capsule-box and sphere-box verdicts (with their sphere shortcuts) follow the exact distance") {
    std::mt19937_64 rng(23);
    std::uniform_real_distribution<double> u(-2, 2), h(0.05, 1), r(0, 0.6);
    int hits = 0, misses = 0;
    for (int k = 0; k < 50000; ++k) {
        const np::Shape b = box({u(rng), u(rng), u(rng)}, {h(rng), h(rng), h(rng)}, random_rotation(rng));
        const Vec3 a{u(rng), u(rng), u(rng)};
        const Vec3 e = k % 3 == 0 ? a : Vec3{u(rng), u(rng), u(rng)};
        const double radius = k % 7 == 0 ? 0.0 : r(rng);
        const np::Shape c = capsule(a, e, radius);
        const double d = std::sqrt(np::segment_box_sq(a, e, b.pose, b.half));
        if (std::fabs(d - radius) < 1e-9) continue;
        const bool want = d < radius;
        CHECK(both_ways(b, c) == want);
        (want ? hits : misses)++;
    }
    CHECK(hits > 5000);
    CHECK(misses > 5000);
}

TEST_CASE("box-box: face, edge and corner contact; rotated; nested") {
    const np::Shape a = box({0, 0, 0}, {1, 1, 1});
    CHECK(both_ways(a, box({2, 0, 0}, {1, 1, 1})));
    CHECK_FALSE(both_ways(a, box({2 + 1e-6, 0, 0}, {1, 1, 1})));
    CHECK(both_ways(a, box({2, 2, 2}, {1, 1, 1})));  // corner to corner
    CHECK_FALSE(both_ways(a, box({2, 2, 2 + 1e-6}, {1, 1, 1})));
    CHECK(both_ways(a, box({0.1, 0.2, 0.3}, {0.1, 0.1, 0.1})));  // nested
    // A cube turned 45 degrees about z: its vertical edge reaches sqrt(2) from its centre.
    const double s2 = std::sqrt(2.0);
    CHECK(both_ways(a, box({1 + s2 - 1e-6, 0, 0}, {1, 1, 1}, rot_z(kPi / 4))));
    CHECK_FALSE(both_ways(a, box({1 + s2 + 1e-6, 0, 0}, {1, 1, 1}, rot_z(kPi / 4))));
    // Edge against edge, separated only by a cross-product axis: a cube turned about x by 45
    // degrees (edge along x at the bottom) over a cube turned about y (edge along y at the top).
    const np::Shape e1 = box({0, 0, 0}, {1, 1, 1}, axis_angle({0, 1, 0}, kPi / 4));
    const double gap = 2 * s2;
    CHECK(both_ways(e1, box({0, 0, gap - 1e-6}, {1, 1, 1}, axis_angle({1, 0, 0}, kPi / 4))));
    CHECK_FALSE(both_ways(e1, box({0, 0, gap + 1e-6}, {1, 1, 1}, axis_angle({1, 0, 0}, kPi / 4))));
    // Exactly parallel boxes (the epsilon must not break face tests).
    CHECK_FALSE(both_ways(box({0, 0, 0}, {1, 1, 1}, rot_z(0.3)), box({0, 0, 2.01}, {1, 1, 1}, rot_z(0.3))));
}

TEST_CASE("box-box agrees with an edge-based reference on random pairs") {
    // Two convex polytopes meet iff an edge of one meets the other (or one holds the other,
    // which is caught by its edges too once the inner box's edges lie inside).
    std::mt19937_64 rng(13);
    std::uniform_real_distribution<double> u(-1.5, 1.5), h(0.1, 1);
    int hits = 0, misses = 0;
    for (int k = 0; k < 20000; ++k) {
        const np::Shape a = box({u(rng), u(rng), u(rng)}, {h(rng), h(rng), h(rng)}, random_rotation(rng));
        const np::Shape b = box({u(rng), u(rng), u(rng)}, {h(rng), h(rng), h(rng)}, random_rotation(rng));
        const auto edges_min = [](const np::Shape& x, const np::Shape& y) {
            double m = INFINITY;
            const double sx[2] = {-1, 1};
            for (int axis = 0; axis < 3; ++axis)
                for (double s1 : sx)
                    for (double s2 : sx) {
                        Vec3 p{0, 0, 0}, q{0, 0, 0};
                        double* pp = &p.x;
                        double* qq = &q.x;
                        const double hh[3] = {x.half.x, x.half.y, x.half.z};
                        const int o1 = (axis + 1) % 3, o2 = (axis + 2) % 3;
                        pp[axis] = -hh[axis];
                        qq[axis] = hh[axis];
                        pp[o1] = qq[o1] = s1 * hh[o1];
                        pp[o2] = qq[o2] = s2 * hh[o2];
                        m = std::min(m, np::segment_box_sq(x.pose * p, x.pose * q, y.pose, y.half));
                    }
            return m;
        };
        const double d = std::min(edges_min(a, b), edges_min(b, a));
        if (d > 1e-12 && d < 1e-6) continue;  // too close to contact to call
        const bool ref = d <= 1e-12;
        CHECK(np::box_box(a.pose, a.half, b.pose, b.half) == ref);
        (ref ? hits : misses)++;
    }
    CHECK(hits > 1000);
    CHECK(misses > 1000);
}

TEST_CASE("BVH query equals brute force over 5000 random obstacles") {
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(-10, 10), s(0.01, 0.5);
    std::vector<Aabb> boxes(5000);
    for (auto& b : boxes) {
        const Vec3 c{u(rng), u(rng), u(rng)};
        const Vec3 e{s(rng), s(rng), s(rng)};
        b = {c - e, c + e};
    }
    const Bvh bvh(boxes);
    std::vector<std::uint32_t> stack(bvh.stack_size());
    CHECK(bvh.stack_size() < 40);
    std::size_t total = 0;
    for (int k = 0; k < 2000; ++k) {
        const Vec3 c{u(rng), u(rng), u(rng)};
        const Vec3 e{2 * s(rng), 2 * s(rng), 2 * s(rng)};
        const Aabb q{c - e, c + e};
        std::vector<std::uint32_t> got, want;
        (void)bvh.any(q, stack.data(), [&](std::uint32_t i) {
            got.push_back(i);
            return false;
        });
        for (std::uint32_t i = 0; i < boxes.size(); ++i)
            if (overlaps(boxes[i], q)) want.push_back(i);
        std::sort(got.begin(), got.end());
        CHECK(got == want);
        total += want.size();
        // Early exit: the first hit stops the query.
        int calls = 0;
        const bool any = bvh.any(q, stack.data(), [&](std::uint32_t) { return ++calls, true; });
        CHECK(any == !want.empty());
        CHECK(calls == (want.empty() ? 0 : 1));
    }
    CHECK(total > 100);
}

TEST_CASE("axis masks: a superset of the overlapping boxes, in increasing order, 1 to 256 boxes") {
    for (const std::size_t n : {1u, 15u, 64u, 65u, 100u, 256u})
        for (const int axes : {2, 3}) {
            std::mt19937_64 rng(23 + n + static_cast<std::size_t>(axes));
            std::uniform_real_distribution<double> u(-5, 5), s(0.01, 1.5);
            std::vector<Aabb> boxes(n);
            for (auto& b : boxes) {
                const Vec3 c{u(rng), u(rng), axes == 2 ? 0.0 : u(rng)};
                const Vec3 e{s(rng), s(rng), axes == 2 ? 0.5 : s(rng)};
                b = {c - e, c + e};
            }
            const AxisMasks masks(boxes, axes);
            std::size_t overlapping = 0, candidates = 0;
            for (int k = 0; k < 3000; ++k) {
                // Queries inside, around and far outside the boxes' extent.
                const double spread = k % 3 == 0 ? 20.0 : 1.0;
                const Vec3 c{spread * u(rng), spread * u(rng), axes == 2 ? 0.0 : spread * u(rng)};
                const Vec3 e{s(rng), s(rng), s(rng)};
                const Aabb q{c - e, c + e};
                std::vector<std::uint32_t> got;
                (void)masks.any(q, [&](std::uint32_t i) {
                    got.push_back(i);
                    return false;
                });
                CHECK(std::is_sorted(got.begin(), got.end()));
                CHECK(std::adjacent_find(got.begin(), got.end()) == got.end());
                for (std::uint32_t i = 0; i < n; ++i)
                    if (overlaps(boxes[i], q)) {
                        ++overlapping;
                        CHECK(std::binary_search(got.begin(), got.end(), i));
                    }
                for (const std::uint32_t i : got) CHECK(i < n);
                candidates += got.size();
                // Early exit: the first candidate that the caller accepts ends the query.
                int calls = 0;
                const bool any = masks.any(q, [&](std::uint32_t) { return ++calls, true; });
                CHECK(any == !got.empty());
                CHECK(calls == (got.empty() ? 0 : 1));
            }
            CHECK(overlapping > 0);
            // A superset, but a useful one: at most a few times the true overlaps, plus a little.
            CHECK(candidates <= 4 * overlapping + 3000);
        }
    // NaN coordinates take no bin out of range.
    const std::vector<Aabb> one = {{{0, 0, 0}, {1, 1, 1}}};
    const AxisMasks masks(one, 3);
    const Aabb nan{{NAN, NAN, NAN}, {NAN, NAN, NAN}};
    (void)masks.any(nan, [](std::uint32_t i) { CHECK(i == 0); return false; });
}

TEST_CASE("near cells list every box within the radius of a point, in increasing order") {
    std::mt19937_64 rng(23);
    std::uniform_real_distribution<double> u(-5, 5), s(0.01, 0.4), big(0.5, 3);
    std::vector<Aabb> boxes(400);
    for (std::size_t i = 0; i < boxes.size(); ++i) {
        const Vec3 c{u(rng), u(rng), u(rng)};
        const double k = i % 50 == 0 ? big(rng) : 1.0;  // a few large boxes
        const Vec3 e{k * s(rng), k * s(rng), k * s(rng)};
        boxes[i] = {c - e, c + e};
    }
    Aabb all = boxes[0];
    for (const Aabb& b : boxes)
        all = {{std::min(all.lo.x, b.lo.x), std::min(all.lo.y, b.lo.y), std::min(all.lo.z, b.lo.z)},
               {std::max(all.hi.x, b.hi.x), std::max(all.hi.y, b.hi.y), std::max(all.hi.z, b.hi.z)}};
    const double radius = 0.3;
    // A region smaller than the grown union on x: points beyond it on x but near boxes must get
    // every box, points far from all boxes none.
    const Aabb region{{-4, all.lo.y - 0.5, all.lo.z - 0.5}, {4, all.hi.y + 0.5, all.hi.z + 0.5}};
    const NearCells near(boxes, all, region, radius, 0.15, std::size_t{1} << 20);
    REQUIRE(!near.empty());
    // Each cell's centre lies in that cell.
    const std::uint32_t* count = near.counts();
    for (std::uint32_t z = 0; z < count[2]; z += 3)
        for (std::uint32_t y = 0; y < count[1]; y += 2)
            for (std::uint32_t x = 0; x < count[0]; ++x)
                REQUIRE(near.cell_of(near.centre(x, y, z)) == (z * count[1] + y) * count[0] + x);
    const auto distance = [](const Aabb& b, Vec3 p) {
        const double dx = std::max({b.lo.x - p.x, p.x - b.hi.x, 0.0}), dy = std::max({b.lo.y - p.y, p.y - b.hi.y, 0.0});
        const double dz = std::max({b.lo.z - p.z, p.z - b.hi.z, 0.0});
        return std::sqrt(dx * dx + dy * dy + dz * dz);
    };
    std::size_t listed = 0, within = 0, within_cells = 0, outside_all = 0;
    for (int k = 0; k < 20000; ++k) {
        // Inside, at cell faces (a coordinate on the lattice) and beyond the region.
        Vec3 p{1.5 * u(rng), 1.5 * u(rng), 1.5 * u(rng)};
        if (k % 4 == 1) p.x = region.lo.x + 0.15 * static_cast<double>(static_cast<int>(u(rng) + 5) * 5 / 5);
        const std::uint32_t c = near.cell_of(p);
        std::vector<std::uint32_t> got(near.begin(c), near.end(c));
        CHECK(std::is_sorted(got.begin(), got.end()));
        const bool in_cells = c < near.cells();
        for (std::uint32_t i = 0; i < boxes.size(); ++i)
            if (distance(boxes[i], p) <= radius) {
                ++within;
                within_cells += in_cells;
                CHECK(std::binary_search(got.begin(), got.end(), i));
            }
        if (in_cells) listed += got.size();
        outside_all += !in_cells && got.size() == boxes.size();
    }
    CHECK(within > 1000);
    CHECK(outside_all > 100);
    // A useful superset: a cell lists boxes within the radius of any of its points.
    CHECK(listed < 10 * within_cells);
    const Vec3 far{all.hi.x + radius + 0.01, 0, 0};
    CHECK(near.begin(near.cell_of(far)) == near.end(near.cell_of(far)));
}

TEST_CASE("grid query equals brute force over 5000 random obstacles, planar and spatial") {
    for (const bool planar : {false, true}) {
        std::mt19937_64 rng(planar ? 17 : 19);
        std::uniform_real_distribution<double> u(-10, 10), s(0.01, 0.5), big(0.5, 6);
        std::vector<Aabb> boxes(5000);
        for (std::size_t i = 0; i < boxes.size(); ++i) {
            const Vec3 c{u(rng), u(rng), planar ? 0.0 : u(rng)};
            // A few large boxes, which span many cells.
            const double k = i % 100 == 0 ? big(rng) : s(rng);
            const Vec3 e{k * s(rng) * 2, k * s(rng) * 2, planar ? 0.5 : k * s(rng) * 2};
            boxes[i] = {c - e, c + e};
        }
        const Grid grid(boxes, planar);
        CHECK(grid.cells() > 1000);
        Grid::Scratch scratch = grid.make_scratch();
        std::size_t total = 0;
        for (int k = 0; k < 3000; ++k) {
            // Queries inside, straddling and outside the obstacles' bounds.
            const Vec3 c{1.3 * u(rng), 1.3 * u(rng), planar ? 0.0 : 1.3 * u(rng)};
            const Vec3 e{2 * s(rng), 2 * s(rng), planar ? 0.1 : 2 * s(rng)};
            const Aabb q{c - e, c + e};
            std::vector<std::uint32_t> got, want;
            (void)grid.any(q, scratch, [&](std::uint32_t i) {
                got.push_back(i);
                return false;
            });
            for (std::uint32_t i = 0; i < boxes.size(); ++i)
                if (overlaps(boxes[i], q)) want.push_back(i);
            std::sort(got.begin(), got.end());
            CHECK(got == want);  // each item once
            total += want.size();
            int calls = 0;
            CHECK(grid.any(q, scratch, [&](std::uint32_t) { return ++calls, true; }) == !want.empty());
            CHECK(calls == (want.empty() ? 0 : 1));
        }
        CHECK(total > 1000);
    }
}

namespace {

// All-pairs reference for the native checker: every body against every obstacle and pair.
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

void random_config(const Level& l, std::mt19937_64& rng, double* q) {
    for (std::size_t i = 0; i < l.stride; ++i) q[i] = std::uniform_real_distribution<double>(l.lower[i], l.upper[i])(rng);
    if (l.base == BaseMode::SE3) {
        std::normal_distribution<double> n;
        double s = 0;
        for (int i = 3; i < 7; ++i) {
            q[i] = n(rng);
            s += q[i] * q[i];
        }
        for (int i = 3; i < 7; ++i) q[i] /= std::sqrt(s);
    }
}

}  // namespace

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

TEST_CASE("planar capsule-box fast path gives the verdicts of the 3D routine") {
    std::mt19937_64 rng(31);
    std::uniform_real_distribution<double> u(-2, 2), h(0.05, 1), r(0, 0.6), yaw(-kPi, kPi);
    int hits = 0, misses = 0;
    for (int k = 0; k < 50000; ++k) {
        const np::Shape b = box({u(rng), u(rng), 0}, {h(rng), h(rng), 0.5}, rot_z(yaw(rng)));
        const Vec3 a{u(rng), u(rng), 0};
        const Vec3 e = k % 3 == 0 ? a : Vec3{u(rng), u(rng), 0};
        const double radius = k % 7 == 0 ? 0.0 : r(rng);
        const bool want = np::segment_box_within(a, e, b.pose, b.half, radius);
        CHECK(np::segment_box_within_planar(a, e, b.pose, b.half, radius) == want);
        (want ? hits : misses)++;
        // The unturned-box variant against the 3D routine on the same box, not turned.
        const np::Shape straight = box(b.pose.pos, b.half);
        CHECK(np::segment_box_within_planar<true>(a, e, straight.pose, straight.half, radius) ==
              np::segment_box_within(a, e, straight.pose, straight.half, radius));
    }
    CHECK(hits > 5000);
    CHECK(misses > 5000);
    // Touching counts, on a face and at a corner of a turned box.
    const np::Shape t = box({0, 0, 0}, {1, 0.5, 0.5}, rot_z(kPi / 2));
    CHECK(np::segment_box_within_planar({0.5, -3, 0}, {0.5, 3, 0}, t.pose, t.half, 0));
    CHECK_FALSE(np::segment_box_within_planar({0.5 + 1e-9, -3, 0}, {0.5 + 1e-9, 3, 0}, t.pose, t.half, 0));
    CHECK(np::segment_box_within_planar({3.5, 5, 0}, {3.5, 5, 0}, t.pose, t.half, 5));  // corner (0.5, 1)
    CHECK_FALSE(np::segment_box_within_planar({3.5, 5, 0}, {3.5, 5, 0}, t.pose, t.half, 4.999));
}

TEST_CASE("the cross-axis shortcut of the capsule-box test says apart only where the minimisation does") {
    std::mt19937_64 rng(47);
    std::uniform_real_distribution<double> u(-2, 2), h(0.01, 1), t(0, 1);
    int decided = 0, grazing = 0;
    for (int k = 0; k < 200000; ++k) {
        const Vec3 half{h(rng), h(rng), h(rng)};
        const Vec3 a{u(rng), u(rng), u(rng)};
        const Vec3 b = k % 5 == 0 ? Vec3{a.x, u(rng), a.z} : Vec3{u(rng), u(rng), u(rng)};  // some parallel to an axis
        const double d2 = np::local_segment_box_sq<false>(a, b, half, 0);
        if (d2 == 0) continue;
        const double d = std::sqrt(d2);
        // At the computed distance (touching), a hair below and a random radius.
        const double radii[3] = {d, d * (1 - 1e-7), d * t(rng) * 1.2};
        for (const double r : radii) {
            const bool apart = np::local_segment_box_cross_apart(a, b, half, r);
            if (apart) CHECK(d2 > r * r);
            if (r == d) CHECK_FALSE(apart);
            decided += apart;
            grazing += !apart && d2 > r * r;
        }
    }
    CHECK(decided > 50000);
    CHECK(grazing > 0);
    // A segment past a box edge, diagonal to it: no face plane separates, the edge axis does.
    const Vec3 one{1, 1, 1};
    // (The segment's line is 0.3 / sqrt(2) ~ 0.212 from the edge x = y = 1.)
    CHECK(np::local_segment_box_cross_apart({1.1, 1.2, 0}, {1.2, 1.1, 0}, one, 0.1));
    CHECK(np::local_segment_box_sq<false>({1.1, 1.2, 0}, {1.2, 1.1, 0}, one, 0) > 0.1 * 0.1);
    CHECK_FALSE(np::local_segment_box_cross_apart({1.1, 1.2, 0}, {1.2, 1.1, 0}, one, 0.25));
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

TEST_CASE("self pairs proven apart: exactly where a fine search over the joint limits finds them apart") {
    // A 3-link planar arm (links of length 1, radius 0.1): l1 and l3 meet only when joints 2 and
    // 3 fold far enough. A 401 x 401 grid over the joint box, its edges included, gives the
    // least clearance; the proof must hold where that is clearly positive and fail wherever
    // the grid finds contact.
    std::size_t proven = 0, refused = 0;
    for (const double limit_deg : {60.0, 100.0, 105.0, 110.0, 112.0, 113.0, 114.0, 115.0, 135.0, 170.0}) {
        const double limit = limit_deg * kPi / 180;
        const Model m = toy::planar_arm(3, 1.0, 0.1, limit, {});
        double least = INFINITY;
        for (int i = 0; i <= 400; ++i)
            for (int j = 0; j <= 400; ++j) {
                const double q2 = -limit + 2 * limit * i / 400, q3 = -limit + 2 * limit * j / 400;
                const Vec3 p2{1 + std::cos(q2), std::sin(q2), 0};
                const Vec3 p3 = p2 + Vec3{std::cos(q2 + q3), std::sin(q2 + q3), 0};
                least = std::min(least, std::sqrt(np::segment_segment_sq({0, 0, 0}, {1, 0, 0}, p2, p3)) - 0.2);
            }
        const ApartProof p = prove_apart(m, link_steps(m.chain), 0, 2, 1e-6, std::size_t{1} << 20);
        CAPTURE(limit_deg);
        CAPTURE(least);
        if (least > 0.05) CHECK(p.apart);
        if (least <= 0) CHECK(!p.apart);
        proven += p.apart, refused += !p.apart;
    }
    CHECK(proven >= 4);  // up to 110 degrees l3 keeps well clear of l1
    CHECK(refused >= 3);
    // With no movable joint between them, one fixed clearance: l1 and l3 of the arm with joints
    // 2 and 3 fixed, straight (0.8 apart), then with link 2 turned back onto link 1 (touching).
    Model fixed = toy::planar_arm(3, 1.0, 0.1, 1.0, {});
    for (const std::size_t j : {1, 2}) fixed.chain.joint_kind[j] = JointKind::Fixed, fixed.chain.joint_coordinate[j] = -1;
    CHECK(prove_apart(fixed, link_steps(fixed.chain), 0, 2, 1e-6, 100).apart);
    fixed.chain.next[0].rot = to_matrix(Quat{0, 0, 1, 0});  // half a turn about z
    CHECK(!prove_apart(fixed, link_steps(fixed.chain), 0, 2, 1e-6, 100).apart);
}

TEST_CASE("self pairs proven apart never touch at random angles within the limits") {
    std::mt19937_64 rng(31);
    std::size_t proven = 0, tried = 0;
    for (Model m : {toy::spatial_snake(4, 0.3, {}), toy::spatial_arm7({}), toy::planar_snake(5, 0.25, {})}) {
        const std::vector<LinkStep> steps = link_steps(m.chain);
        const Level& l = m.levels.back();
        std::vector<double> q(m.chain.links(), 0.0);
        for (std::uint32_t k = l.pair_begin; k < l.pair_end; ++k) {
            const std::uint32_t a = m.self_pairs.a[k], b = m.self_pairs.b[k];
            ++tried;
            if (!prove_apart(m, steps, a, b, 1e-6, 8192).apart) continue;
            ++proven;
            for (int s = 0; s < 20000; ++s) {
                for (std::size_t j = 0; j < m.chain.links(); ++j)
                    if (m.chain.joint_coordinate[j] >= 0)
                        q[static_cast<std::size_t>(m.chain.joint_coordinate[j])] =
                            std::uniform_real_distribution<double>(m.chain.joint_lower[j], m.chain.joint_upper[j])(rng);
                std::vector<Pose> frames(m.chain.links() + 1);
                for (std::size_t j = 0; j < m.chain.links(); ++j) next_frame(steps[j], frames[j], q.data(), frames[j + 1]);
                const auto shape = [&](std::uint32_t i) {
                    return np::make_shape(m.bodies.kind[i], frames[m.bodies.frame[i]] * m.bodies.local[i], m.bodies.half[i],
                                          m.bodies.radius[i]);
                };
                REQUIRE(!np::overlap(shape(a), shape(b)));
            }
        }
    }
    CHECK(proven >= 3);
    CHECK(proven < tried);
}
