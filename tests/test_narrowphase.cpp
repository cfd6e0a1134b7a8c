// The narrow phase (engine/collision/narrowphase.hpp): every pair of shape kinds against
// hand-placed cases and fine reference searches, the sphere shortcuts, the planar fast path and
// the cross-axis shortcut of the capsule-box test.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "engine/collision/narrowphase.hpp"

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

// The least of a convex f over [0, 1], by golden-section search (its ends included).
template <class F>
double golden_min(const F& f) {
    double lo = 0, hi = 1;
    const double g = (std::sqrt(5.0) - 1) / 2;
    for (int i = 0; i < 200; ++i) {
        const double m1 = hi - g * (hi - lo), m2 = lo + g * (hi - lo);
        if (f(m1) < f(m2)) hi = m2;
        else lo = m1;
    }
    return std::min({f(0), f(1), f(0.5 * (lo + hi))});
}

// Reference: minimise the convex squared distance along the segment.
double segment_box_reference(Vec3 a, Vec3 b, const Pose& box_pose, Vec3 h) {
    return golden_min([&](double t) { return np::point_box_sq(a + t * (b - a), box_pose, h); });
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
        const double ref = golden_min([&](double s) { return np::point_segment_sq(a0 + s * (a1 - a0), b0, b1); });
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
