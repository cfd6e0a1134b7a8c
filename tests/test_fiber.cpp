// Projections between levels, uniform and fiber sampling, and the random generator.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "engine/planner/fiber.hpp"
#include "engine/planner/fiber_base.hpp"
#include "engine/core/setting_names.hpp"
#include "engine/core/kinematics.hpp"
#include "engine/core/rng.hpp"
#include "engine/core/space.hpp"
#include "tools/scenes/toy_models.hpp"

namespace {

constexpr double kPi = std::numbers::pi;

bool within_bounds(const qs::Metric& m, const double* q) {
    for (std::size_t i = 0; i < m.stride(); ++i) {
        if (m.kind[i] == qs::CoordKind::Wrapped) {
            if (!(q[i] >= -kPi && q[i] < kPi)) return false;
        } else if (!(q[i] >= m.lower[i] && q[i] <= m.upper[i])) {
            return false;
        }
    }
    return true;
}

double quat_norm(const double* q) { return std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]); }

// Composing a vertex of `small` with a fiber sample and projecting back gives the vertex, and
// the fiber coordinates cover their whole range.
void check_roundtrip(const qs::Model& m, std::size_t small_i, std::size_t large_i) {
    const qs::Level& small = m.levels[small_i];
    const qs::Level& large = m.levels[large_i];
    REQUIRE(qs::is_quotient(small, large));
    const qs::Metric ms = qs::metric_for(small), ml = qs::metric_for(large);
    qs::Rng rng(7);
    std::vector<double> base(small.stride), x(large.stride), back(small.stride);
    std::vector<double> lo(large.stride, 1e9), hi(large.stride, -1e9);
    for (int n = 0; n < 2000; ++n) {
        qs::sample_uniform(ms, rng, base.data());
        qs::sample_fiber(small, large, ml, base.data(), rng, x.data());
        CHECK(within_bounds(ml, x.data()));
        qs::project(large, small, x.data(), back.data());
        CHECK(back == base);
        for (std::size_t i = 0; i < large.stride; ++i) {
            lo[i] = std::min(lo[i], x[i]);
            hi[i] = std::max(hi[i], x[i]);
        }
        if (large.base == qs::BaseMode::SE3) CHECK(quat_norm(x.data() + 3) == doctest::Approx(1).epsilon(1e-12));
    }
    // Every fiber coordinate spreads over at least 90% of its range.
    const std::size_t bs = qs::joint_offset(small.base), bl = qs::joint_offset(large.base);
    for (std::size_t i = bl + small.joint_dofs; i < large.stride; ++i)
        CHECK(hi[i] - lo[i] > 0.9 * (ml.upper[i] - ml.lower[i]));
    if (bs < bl && large.base == qs::BaseMode::SE2) CHECK(hi[2] - lo[2] > 0.9 * 2 * kPi);
}

}  // namespace

TEST_CASE("rng: same seed same stream, ranges respected") {
    qs::Rng a(42), b(42), c(43);
    bool differs = false;
    for (int i = 0; i < 1000; ++i) {
        const auto x = a.next();
        CHECK(x == b.next());
        differs |= x != c.next();
    }
    CHECK(differs);
    qs::Rng r(1);
    std::vector<int> hist(7, 0);
    for (int i = 0; i < 70000; ++i) {
        const double u = r.uniform01();
        CHECK((u >= 0 && u < 1));
        const auto k = r.below(7);
        REQUIRE(k < 7);
        ++hist[k];
    }
    for (int h : hist) CHECK(std::abs(h - 10000) < 500);
}

TEST_CASE("rng: quaternions are unit and uniform (each component's mean square is 1/4)") {
    qs::Rng r(3);
    double sq[4] = {0, 0, 0, 0};
    const int n = 40000;
    for (int i = 0; i < n; ++i) {
        const qs::Quat q = r.quaternion();
        const double c[4] = {q.x, q.y, q.z, q.w};
        CHECK(quat_norm(c) == doctest::Approx(1).epsilon(1e-12));
        for (int k = 0; k < 4; ++k) sq[k] += c[k] * c[k];
    }
    for (double s : sq) CHECK(s / n == doctest::Approx(0.25).epsilon(0.04));
}

TEST_CASE("project keeps a prefix of the joints and drops the base rotation") {
    qs::Model snake = qs::toy::planar_snake(4, 0.3, {1, 2});  // levels R2, SE2, SE2R1, SE2R2, full
    REQUIRE(snake.levels.size() == 5);
    const qs::Level& full = snake.full_level();
    const std::vector<double> q = {1.5, -2, 0.7, 0.1, 0.2, 0.3, 0.4};
    std::vector<double> out;
    out.resize(2);
    qs::project(full, snake.levels[0], q.data(), out.data());
    CHECK(out == std::vector<double>{1.5, -2});
    out.resize(3);
    qs::project(full, snake.levels[1], q.data(), out.data());
    CHECK(out == std::vector<double>{1.5, -2, 0.7});
    out.resize(5);
    qs::project(full, snake.levels[3], q.data(), out.data());
    CHECK(out == std::vector<double>{1.5, -2, 0.7, 0.1, 0.2});

    qs::Model s3 = qs::toy::spatial_snake(3, 0.3, {1});  // R3, SE3, SE3R1, full
    const std::vector<double> q3 = {1, 2, 3, 0, 0, std::sqrt(0.5), std::sqrt(0.5), 0.1, 0.2, 0.3};
    out.resize(3);
    qs::project(s3.full_level(), s3.levels[0], q3.data(), out.data());
    CHECK(out == std::vector<double>{1, 2, 3});
    out.resize(8);
    qs::project(s3.full_level(), s3.levels[2], q3.data(), out.data());
    CHECK(out == std::vector<double>(q3.begin(), q3.begin() + 8));
}

TEST_CASE("is_quotient accepts simplifications only") {
    qs::Model snake = qs::toy::planar_snake(4, 0.3, {2});  // R2, SE2, SE2R2, full
    const auto& L = snake.levels;
    CHECK(qs::is_quotient(L[0], L[1]));
    CHECK(qs::is_quotient(L[0], L[3]));
    CHECK(qs::is_quotient(L[1], L[2]));
    CHECK(qs::is_quotient(L[2], L[3]));
    CHECK_FALSE(qs::is_quotient(L[1], L[0]));
    CHECK_FALSE(qs::is_quotient(L[3], L[2]));
    CHECK_FALSE(qs::is_quotient(L[2], L[2]));
    CHECK(qs::is_quotient(L[2], L[2], false));
    qs::Model s3 = qs::toy::spatial_snake(2, 0.3, {});
    CHECK_FALSE(qs::is_quotient(L[0], s3.levels[1]));  // R2 under SE3: different worlds
    CHECK(qs::fiber_dimension(L[0], L[3]) == 5);
}

TEST_CASE("fiber samples project back onto their base vertex and cover the fiber") {
    SUBCASE("arm: R2 under R5") {
        qs::Model arm = qs::toy::planar_arm(5, 0.4, 0.05, 2.5, {2});
        check_roundtrip(arm, 0, 1);
    }
    SUBCASE("planar snake: R2 -> SE2 -> SE2R2 -> full, and R2 -> full") {
        qs::Model snake = qs::toy::planar_snake(4, 0.3, {2});
        check_roundtrip(snake, 0, 1);
        check_roundtrip(snake, 1, 2);
        check_roundtrip(snake, 2, 3);
        check_roundtrip(snake, 0, 3);
    }
    SUBCASE("spatial snake: R3 -> SE3 -> SE3R1 -> full") {
        qs::Model s3 = qs::toy::spatial_snake(3, 0.3, {1});
        check_roundtrip(s3, 0, 1);
        check_roundtrip(s3, 1, 2);
        check_roundtrip(s3, 2, 3);
        check_roundtrip(s3, 0, 3);
    }
}

TEST_CASE("uniform samples stay in bounds, wrapped angles in [-pi, pi)") {
    qs::Model snake = qs::toy::planar_snake(3, 0.3, {});
    const qs::Metric m = qs::metric_for(snake.full_level());
    qs::Rng rng(11);
    std::vector<double> x(m.stride());
    double lo = 10, hi = -10;
    for (int i = 0; i < 5000; ++i) {
        qs::sample_uniform(m, rng, x.data());
        CHECK(within_bounds(m, x.data()));
        lo = std::min(lo, x[2]);
        hi = std::max(hi, x[2]);
    }
    CHECK(lo < -3.0);
    CHECK(hi > 3.0);
}

TEST_CASE("euclidean metrics: the straight loops give the general path's bits") {
    const qs::Model arm = qs::toy::planar_arm(7, 0.5, 0.05, 3.0, {2});
    const qs::Model snake = qs::toy::planar_snake(3, 0.3, {});
    // The arm's levels (R^2 and R^7) take the straight loops; SE(2) x R^3 does not.
    const qs::Metric fast = qs::metric_for(arm.full_level()), fast2 = qs::metric_for(arm.levels[0]);
    CHECK(fast.euclidean);
    CHECK(fast2.euclidean);
    CHECK_FALSE(qs::metric_for(snake.full_level()).euclidean);
    for (const qs::Metric* m : {&fast, &fast2}) {
        qs::Metric general = *m;
        general.euclidean = false;
        qs::Rng rng(5);
        const std::size_t n = m->stride();
        std::vector<double> a(n), b(n), x(n), y(n);
        for (int i = 0; i < 2000; ++i) {
            qs::sample_uniform(*m, rng, a.data());
            qs::sample_uniform(*m, rng, b.data());
            CHECK(qs::distance(*m, a.data(), b.data()) == qs::distance(general, a.data(), b.data()));
            const double t = rng.uniform01();
            qs::interpolate(*m, a.data(), b.data(), t, x.data());
            qs::interpolate(general, a.data(), b.data(), t, y.data());
            CHECK(x == y);
        }
    }
}

namespace {

// A random tree on `level`: node i > 0 hangs from a uniformly chosen earlier node; then one
// subtree dies, as after a rejected path.
qs::Tree random_tree(const qs::Level& level, const qs::Metric& m, int nodes, std::uint64_t seed) {
    qs::Tree tree(level.stride, static_cast<std::size_t>(nodes));
    qs::Rng rng(seed);
    std::vector<double> q(level.stride);
    for (int i = 0; i < nodes; ++i) {
        qs::sample_uniform(m, rng, q.data());
        tree.add(q.data(), i == 0 ? qs::kNoParent : static_cast<std::uint32_t>(rng.below(static_cast<std::uint64_t>(i))));
    }
    std::uint32_t victim = 1;
    while (tree.parent(victim) == 0) ++victim;  // a subtree that is not the whole tree
    tree.kill_subtree(victim, [](std::uint32_t) {});
    return tree;
}

// The live tree edge parent(n) -> n that x lies on, found by distances adding up along the
// geodesic and x being interpolate(parent, n, t) for t = d(parent, x) / d(parent, n); kNoParent
// when x lies on none.
std::uint32_t edge_holding(const qs::Tree& tree, const qs::Metric& m, const double* x) {
    std::vector<double> y(m.stride());
    for (std::uint32_t n = 1; n < tree.size(); ++n) {
        if (tree.dead(n)) continue;
        const double* a = tree.config(tree.parent(n));
        const double* b = tree.config(n);
        const double ab = qs::distance(m, a, b), ax = qs::distance(m, a, x), xb = qs::distance(m, x, b);
        if (std::abs(ax + xb - ab) > 1e-9 * (1 + ab)) continue;
        qs::interpolate(m, a, b, ax / ab, y.data());
        bool same = true;
        for (std::size_t i = 0; i < m.stride(); ++i) same &= std::abs(y[i] - x[i]) < 1e-9;
        if (same) return n;
    }
    return qs::kNoParent;
}

}  // namespace

TEST_CASE("fiber base: edge mode takes points on live tree edges, vertex mode live nodes; both repeat") {
    // SE(3) x R^1 under the full snake (slerp and lerp), and SE(2) x R^1 (a wrapped angle).
    const qs::Model spatial = qs::toy::spatial_snake(3, 0.3, {1});  // R3, SE3, SE3R1, full
    const qs::Model planar = qs::toy::planar_snake(3, 0.3, {1});    // R2, SE2, SE2R1, full
    for (const qs::Model* model : {&spatial, &planar}) {
        const qs::Level& small = model->levels[2];
        const qs::Level& large = model->full_level();
        CAPTURE(qs::space_name(small));
        const qs::Metric ms = qs::metric_for(small), ml = qs::metric_for(large);
        const qs::Tree tree = random_tree(small, ms, 120, 5);
        REQUIRE(tree.live() < tree.size());
        std::vector<double> scratch(small.stride), x(large.stride), back(small.stride), base(small.stride);
        std::vector<int> hits(tree.size(), 0);
        qs::Rng rng(11), again(11);
        for (int s = 0; s < 4000; ++s) {
            const double* b = qs::sample_fiber_base(tree, ms, qs::FiberBase::Edge, rng, scratch.data());
            REQUIRE(b == scratch.data());
            base.assign(b, b + small.stride);
            // What GrowQRRT does with it: compose with the fiber; the sample projects back onto the edge.
            qs::sample_fiber(small, large, ml, b, rng, x.data());
            qs::project(large, small, x.data(), back.data());
            REQUIRE(back == base);
            const std::uint32_t n = edge_holding(tree, ms, back.data());
            REQUIRE(n != qs::kNoParent);
            ++hits[n];
            // The same seed draws the same bases, bit for bit.
            const double* b2 = qs::sample_fiber_base(tree, ms, qs::FiberBase::Edge, again, scratch.data());
            CHECK(std::equal(base.begin(), base.end(), b2));
            qs::sample_fiber(small, large, ml, b2, again, x.data());
        }
        // Every live edge is drawn (about 35 times each), no dead one.
        for (std::uint32_t n = 1; n < tree.size(); ++n) CHECK((tree.dead(n) ? hits[n] == 0 : hits[n] > 0));

        qs::Rng vr(11), vr2(11);
        for (int s = 0; s < 1000; ++s) {
            const double* b = qs::sample_fiber_base(tree, ms, qs::FiberBase::Vertex, vr, scratch.data());
            const auto id = static_cast<std::size_t>(b - tree.config(0)) / small.stride;
            REQUIRE(id < tree.size());
            CHECK(b == tree.config(static_cast<std::uint32_t>(id)));
            CHECK_FALSE(tree.dead(static_cast<std::uint32_t>(id)));
            CHECK(b == qs::sample_fiber_base(tree, ms, qs::FiberBase::Vertex, vr2, scratch.data()));
        }

        // A tree without an edge: the root.
        qs::Tree root(small.stride, 1);
        root.add(tree.config(0), qs::kNoParent);
        CHECK(qs::sample_fiber_base(root, ms, qs::FiberBase::Edge, rng, scratch.data()) == root.config(0));
    }
}

TEST_CASE("setting value names: fiber bases and extension") {
    CHECK(qs::parse_fiber_base("vertex") == qs::FiberBase::Vertex);
    CHECK(qs::parse_fiber_base("edge") == qs::FiberBase::Edge);
    CHECK_FALSE(qs::parse_fiber_base("Edge").has_value());
    CHECK_FALSE(qs::parse_fiber_base("").has_value());
    CHECK(std::string(qs::to_string(qs::FiberBase::Edge)) == "edge");
    CHECK(std::string(qs::to_string(qs::FiberBase::Vertex)) == "vertex");
    CHECK(qs::parse_extend("whole") == qs::Extend::Whole);
    CHECK(qs::parse_extend("partial") == qs::Extend::Partial);
    CHECK_FALSE(qs::parse_extend("Partial").has_value());
    CHECK_FALSE(qs::parse_extend("").has_value());
    CHECK(std::string(qs::to_string(qs::Extend::Whole)) == "whole");
    CHECK(std::string(qs::to_string(qs::Extend::Partial)) == "partial");
}

TEST_CASE("quaternion distance: exactly 0 for a rotation with itself, accurate at small angles") {
    // Unit quaternions from roll, pitch, yaw often have q . q an ulp or two below 1, where
    // acos(q . q) is 1.5e-8 or more: far above the planner's 1e-9 goal tolerance.
    qs::Rng rng(11);
    int below_one = 0;
    for (int i = 0; i < 2000; ++i) {
        const qs::Quat q = qs::quat_from_rpy(rng.uniform(-kPi, kPi), rng.uniform(-kPi / 2, kPi / 2), rng.uniform(-kPi, kPi));
        const double a[4] = {q.x, q.y, q.z, q.w}, neg[4] = {-q.x, -q.y, -q.z, -q.w};
        below_one += a[0] * a[0] + a[1] * a[1] + a[2] * a[2] + a[3] * a[3] < 1.0;
        CHECK(qs::quat_angle(a, a) == 0.0);
        CHECK(qs::quat_angle(a, neg) == 0.0);
        // A turn by 2 phi about x: the distance (half the turn) is phi, to a relative 1e-12.
        const double phi = std::pow(10.0, -1 - 9 * rng.uniform01());
        const qs::Quat t = qs::quat_from_rpy(2 * phi, 0, 0);
        const double c[4] = {q.w * t.x + q.x * t.w + q.y * t.z - q.z * t.y, q.w * t.y - q.x * t.z + q.y * t.w + q.z * t.x,
                             q.w * t.z + q.x * t.y - q.y * t.x + q.z * t.w, q.w * t.w - q.x * t.x - q.y * t.y - q.z * t.z};
        CHECK(qs::quat_angle(a, c) == doctest::Approx(phi).epsilon(1e-9));
    }
    CHECK(below_one > 100);  // the case that broke the goal test is common, not contrived
    // Far apart: the same value as acos |a . b|.
    const double x[4] = {1, 0, 0, 0}, y[4] = {std::sqrt(0.5), std::sqrt(0.5), 0, 0}, z[4] = {0, 0, 0, 1};
    CHECK(qs::quat_angle(x, y) == doctest::Approx(kPi / 4).epsilon(1e-15));
    CHECK(qs::quat_angle(x, z) == doctest::Approx(kPi / 2).epsilon(1e-15));
}

TEST_CASE("only continuous joints wrap: a revolute joint's full turn keeps its stops") {
    qs::Level l;
    l.joint_dofs = 3;
    l.stride = 3;
    l.lower = {-kPi, -2 * kPi, -kPi};
    l.upper = {kPi, 2 * kPi, kPi};
    l.continuous = {0, 0, 1};
    const qs::Metric m = qs::metric_for(l);
    CHECK(m.kind[0] == qs::CoordKind::Linear);
    CHECK(m.kind[1] == qs::CoordKind::Linear);
    CHECK(m.kind[2] == qs::CoordKind::Wrapped);
    // From 170 to -170 degrees: the revolute joints go the long way through 0, the continuous one
    // the short way through 180.
    const double a[3] = {170 * kPi / 180, 170 * kPi / 180, 170 * kPi / 180};
    const double b[3] = {-170 * kPi / 180, -170 * kPi / 180, -170 * kPi / 180};
    double mid[3];
    qs::interpolate(m, a, b, 0.5, mid);
    CHECK(mid[0] == doctest::Approx(0).epsilon(1e-12));
    CHECK(mid[1] == doctest::Approx(0).epsilon(1e-12));
    CHECK(std::fabs(mid[2]) == doctest::Approx(kPi).epsilon(1e-12));
    // Samples of the revolute joints stay within their limits, two turns included.
    qs::Rng rng(3);
    double lo1 = 0, hi1 = 0;
    for (int i = 0; i < 4000; ++i) {
        double q[3];
        qs::sample_uniform(m, rng, q);
        REQUIRE(q[1] >= -2 * kPi);
        REQUIRE(q[1] <= 2 * kPi);
        lo1 = std::min(lo1, q[1]);
        hi1 = std::max(hi1, q[1]);
    }
    CHECK(lo1 < -1.9 * kPi);  // the second turn is used, not folded onto the first
    CHECK(hi1 > 1.9 * kPi);
}
