// Edge validation: which states are checked, in what order, and that thin obstacles are found.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <span>
#include <vector>

#include "engine/core/checker.hpp"
#include "engine/collision/collision.hpp"
#include "engine/collision/fcl_checker.hpp"
#include "engine/core/kinematics.hpp"
#include "engine/planner/motion.hpp"
#include "engine/core/space.hpp"
#include "engine/core/sweep.hpp"
#include "tools/scenes/toy_models.hpp"

namespace {

// Records every state it is asked about; collides when the first coordinate lies in [lo, hi].
struct BandChecker {
    std::size_t stride = 1;
    double lo = 1e9, hi = -1e9;
    std::vector<double> seen;  // first coordinates, in the order asked
    std::uint64_t calls = 0, n = 0;

    std::int64_t first_collision(std::size_t, std::span<const double> configs) {
        ++calls;
        for (std::size_t c = 0; c * stride < configs.size(); ++c) {
            ++n;
            const double x = configs[c * stride];
            seen.push_back(x);
            if (x >= lo && x <= hi) return static_cast<std::int64_t>(c);
        }
        return -1;
    }
    std::uint64_t checks() const { return n; }
};
static_assert(qs::CollisionChecker<BandChecker>);

// A band around 0.5 in the first of two coordinates, wider than one step, so that some state of
// an edge across it must land in it.
BandChecker middle_band(double step) {
    BandChecker band;
    band.stride = 2;
    band.lo = 0.5 - 0.6 * step;
    band.hi = 0.5 + 0.6 * step;
    return band;
}

}  // namespace

TEST_CASE("edge_segments: n = max(1, ceil(d / step))") {
    CHECK(qs::edge_segments(1.0, 0.1) == 10);
    CHECK(qs::edge_segments(1.01, 0.1) == 11);
    CHECK(qs::edge_segments(0.0, 0.1) == 1);
    CHECK(qs::edge_segments(1e-9, 0.1) == 1);
    CHECK(qs::fine_resolution(0.01) == doctest::Approx(0.001));
}

TEST_CASE("a free edge checks exactly the states i/n, i = 1..n, each once, b first") {
    qs::Model arm = qs::toy::planar_arm(2, 0.5, 0.02, 2, {});
    const qs::Metric m = qs::metric_for(arm.full_level());
    BandChecker band;
    band.stride = 2;
    const double a[2] = {0, 0}, b[2] = {1.3, 0};
    const double step = 0.05;
    qs::MotionValidator<BandChecker> motion(m, 0, step);
    REQUIRE(motion.valid(band, a, b));
    const std::uint32_t n = qs::edge_segments(1.3, step);
    REQUIRE(band.seen.size() == n);
    CHECK(band.seen.front() == 1.3);
    CHECK(band.seen[1] == doctest::Approx(0.65));  // then the midpoint
    std::vector<double> expect;
    for (std::uint32_t i = 1; i <= n; ++i) {
        double q[2];
        qs::interpolate(m, a, b, static_cast<double>(i) / n, q);
        expect.push_back(q[0]);
    }
    std::vector<double> got = band.seen;
    std::sort(got.begin(), got.end());
    CHECK(got == expect);  // bit for bit the states `qsplan verify` checks
    CHECK(band.calls < n);  // batched
    CHECK(motion.states() == n);
}

TEST_CASE("a thin band in the middle of a long edge is found after a few states") {
    qs::Model arm = qs::toy::planar_arm(2, 0.5, 0.02, 2, {});
    const qs::Metric m = qs::metric_for(arm.full_level());
    const double step = 0.01;
    BandChecker band = middle_band(step);
    const double a[2] = {0, 0.3}, b[2] = {1, 0.3};
    qs::MotionValidator<BandChecker> motion(m, 0, step);
    CHECK_FALSE(motion.valid(band, a, b));
    CHECK(band.seen.size() <= 4);  // b, then the midpoint
    // A band off the middle is still found, after more states, and never missed.
    band.seen.clear();
    band.lo = 0.731 - 0.6 * step;
    band.hi = 0.731 + 0.6 * step;
    CHECK_FALSE(motion.valid(band, a, b));
    CHECK(band.seen.size() < 100);
    // The first colliding state along the edge, in order, for reports.
    std::uint32_t segments = 0;
    std::vector<double> state;
    const std::uint32_t i = qs::first_colliding_state(band, m, 0, a, b, step, segments, state);
    CHECK(segments == 100);
    CHECK(i == 73);
    CHECK(state[0] == doctest::Approx(0.73));
}

TEST_CASE("free_prefix: the free states in order before the first colliding one, as valid() decides") {
    qs::Model arm = qs::toy::planar_arm(2, 0.5, 0.02, 2, {});
    const qs::Metric m = qs::metric_for(arm.full_level());
    const double step = 0.01;
    const double a[2] = {0, 0.3}, b[2] = {1, 0.3};
    qs::MotionValidator<BandChecker> motion(m, 0, step);
    BandChecker band = middle_band(step);
    band.lo = 0.731 - 0.6 * step;
    band.hi = 0.731 + 0.6 * step;
    std::uint32_t n = 0;
    const std::uint32_t free = motion.free_prefix(band, a, b, n);
    CHECK(n == 100);
    // In order along the edge, nothing past the first hit, batched.
    REQUIRE(band.seen.size() == free + 1);
    CHECK(std::is_sorted(band.seen.begin(), band.seen.end()));
    CHECK(band.seen.back() >= band.lo);
    CHECK(band.calls < band.seen.size());
    std::uint32_t segments = 0;
    std::vector<double> state;
    CHECK(free + 1 == qs::first_colliding_state(band, m, 0, a, b, step, segments, state));
    // A free edge: every state, n of n, exactly as valid().
    BandChecker clear;
    clear.stride = 2;
    CHECK(motion.free_prefix(clear, a, b, n) == n);
    CHECK(clear.seen.size() == n);
    CHECK(motion.valid(clear, a, b));
    // Blocked at the first state: nothing free.
    BandChecker first;
    first.stride = 2;
    first.lo = 0, first.hi = 0.015;
    CHECK(motion.free_prefix(first, a, b, n) == 0);
    CHECK(first.seen.size() == 1);
}

TEST_CASE("check_path: a whole path must join start and goal and be free at every state") {
    qs::Model arm = qs::toy::planar_arm(2, 0.5, 0.02, 2, {});
    const qs::Metric m = qs::metric_for(arm.full_level());
    const double step = 0.01;
    BandChecker band = middle_band(step);
    const double start[2] = {0, 0.3}, goal[2] = {1, 0.3};
    // Around the band (coordinate 0 stays below it, then jumps over it on the last segment).
    const std::vector<double> around = {0, 0.3, 0.4, 0.3, 0.4, 0.3, 1, 0.3};
    std::uint64_t states = 0;
    const auto crossing = qs::check_path(band, m, 0, around, start, goal, step, &states);
    REQUIRE(crossing.has_value());
    CHECK(crossing->kind == qs::PathFault::Kind::Segment);
    CHECK(crossing->segment == 2);
    CHECK(crossing->config[0] == doctest::Approx(0.5).epsilon(0.02));
    // Moved so the band is never crossed: a clear path, every state counted.
    band.lo = 2;
    band.hi = 3;
    const auto clear = qs::check_path(band, m, 0, around, start, goal, step, &states);
    CHECK_FALSE(clear.has_value());
    CHECK(states == 1 + 40 + 1 + 60);  // the first state, then each segment's states (a zero-length one has one)
    // Wrong ends and an empty path are faults too.
    const std::vector<double> short_of_goal = {0, 0.3, 0.9, 0.3};
    CHECK(qs::check_path(band, m, 0, short_of_goal, start, goal, step)->kind == qs::PathFault::Kind::WrongGoal);
    const std::vector<double> elsewhere = {0.1, 0.3, 1, 0.3};
    CHECK(qs::check_path(band, m, 0, elsewhere, start, goal, step)->kind == qs::PathFault::Kind::WrongStart);
    CHECK(qs::check_path(band, m, 0, std::vector<double>{}, start, goal, step)->kind == qs::PathFault::Kind::Empty);
}

TEST_CASE("a thin wall crossed by an arm edge is found by both checkers; a clear edge passes") {
    // One link of length 1 sweeping from 0 to 1 rad across a wall 0.01 thick at 0.5 rad.
    qs::Model arm = qs::toy::planar_arm(1, 1.0, 0.02, 3.0, {});
    const double ang = 0.5;
    qs::toy::add_box(arm, {0.7 * std::cos(ang), 0.7 * std::sin(ang), 0}, {0.3, 0.01, 1}, ang);
    const qs::Metric m = qs::metric_for(arm.full_level());
    const double step = qs::edge_step(m, 0.01);
    qs::NativeChecker native(arm);
    qs::FclChecker fcl(arm);
    const double a[1] = {0}, b[1] = {1}, c[1] = {0.3}, d[1] = {-1};
    REQUIRE(native.is_free(0, a));
    REQUIRE(native.is_free(0, b));
    qs::MotionValidator<qs::NativeChecker> vn(m, 0, step);
    qs::MotionValidator<qs::FclChecker> vf(m, 0, step);
    CHECK_FALSE(vn.valid(native, a, b));
    CHECK_FALSE(vn.valid(native, b, a));
    CHECK_FALSE(vf.valid(fcl, a, b));
    CHECK(vn.valid(native, a, c));
    CHECK(vn.valid(native, a, d));
    CHECK(vf.valid(fcl, a, d));
    // Too coarse a step jumps over the wall: the resolution matters.
    qs::MotionValidator<qs::NativeChecker> coarse(m, 0, 1.0);
    CHECK(coarse.valid(native, a, b));
}

namespace {

// The largest distance any corner point of any body moves between two states, over the
// points that span each body (a capsule's end caps and a box's corners, pushed out by the
// radius along every axis): a lower bound on the true largest body-point motion, which the
// sweep bound must never be below.
double largest_motion(const qs::Model& model, const qs::Level& level, const double* p, const double* q) {
    const std::size_t n = level.body_end - level.body_begin;
    std::vector<qs::Pose> frames(level.links + 1), pa(n), pb(n);
    qs::body_poses(model, level, p, frames.data(), pa.data());
    qs::body_poses(model, level, q, frames.data(), pb.data());
    double worst = 0;
    const qs::Bodies& b = model.bodies;
    for (std::size_t i = 0; i < n; ++i) {
        const std::size_t k = level.body_begin + i;
        const qs::Vec3 h = b.kind[k] == qs::ShapeKind::Box ? b.half[k] : qs::Vec3{b.half[k].x, 0, 0};
        const double r = b.kind[k] == qs::ShapeKind::Box ? 0.0 : b.radius[k];
        for (int corner = 0; corner < 8; ++corner)
            for (int axis = 0; axis < 4; ++axis) {
                qs::Vec3 v{corner & 1 ? h.x : -h.x, corner & 2 ? h.y : -h.y, corner & 4 ? h.z : -h.z};
                if (axis == 1) v.x += r;
                if (axis == 2) v.y += r;
                if (axis == 3 && model.world == qs::WorldKind::Space) v.z += r;
                worst = std::max(worst, qs::norm(pa[i] * v - pb[i] * v));
            }
    }
    return worst;
}

}  // namespace

TEST_CASE("sweep bound: never below the motion of any body point between the states of an edge") {
    std::mt19937_64 rng(7);
    struct Case {
        const char* name;
        qs::Model model;
    };
    std::vector<Case> cases;
    cases.push_back({"planar arm", qs::toy::planar_arm(5, 0.4, 0.05, 2.5, {2})});
    cases.push_back({"planar snake", qs::toy::planar_snake(3, 0.3, {1})});
    cases.push_back({"spatial snake", qs::toy::spatial_snake(3, 0.3, {1})});
    cases.push_back({"spatial arm", qs::toy::spatial_arm7({3})});
    for (Case& c : cases) {
        qs::toy::boxify_links(c.model);  // boxes too, off their link's origin
        for (const qs::Level& level : c.model.levels) {
            const qs::Metric m = qs::metric_for(level);
            const qs::SweepBound s = qs::sweep_bound(c.model, level);
            std::vector<double> a(level.stride), b(level.stride), x(level.stride), y(level.stride);
            double tightest = 1e9;
            for (int trial = 0; trial < 200; ++trial) {
                qs::toy::random_config(level, rng, a.data());
                qs::toy::random_config(level, rng, b.data());
                if (trial % 2) qs::interpolate(m, a.data(), b.data(), 0.05, b.data());  // short edges too
                const double bound = qs::sweep(s, a.data(), b.data());
                constexpr int kParts = 64;
                double along = 0;
                for (int i = 0; i < kParts; ++i) {
                    qs::interpolate(m, a.data(), b.data(), static_cast<double>(i) / kParts, x.data());
                    qs::interpolate(m, a.data(), b.data(), static_cast<double>(i + 1) / kParts, y.data());
                    const double part = largest_motion(c.model, level, x.data(), y.data());
                    INFO(c.name << " level " << level.name << " trial " << trial << " part " << i);
                    REQUIRE(part <= bound / kParts * (1 + 1e-9) + 1e-12);
                    along = std::max(along, part * kParts);
                }
                if (bound > 0) tightest = std::min(tightest, bound / std::max(along, 1e-300));
            }
            // Not trivially conservative: on some edge the bound is within 4x of the motion seen.
            INFO(c.name << " level " << level.name);
            CHECK(tightest <= 4.0);
        }
    }
}

TEST_CASE("sweep bound: one joint turning one capsule is exactly the tip's arc") {
    const qs::Model arm = qs::toy::planar_arm(1, 1.0, 0.1, 3.0, {});
    const qs::SweepBound s = qs::sweep_bound(arm, arm.full_level());
    const double a[1] = {0.2}, b[1] = {-0.5};
    // The capsule spans 0..1 along x with radius 0.1: its farthest point is 1.1 from the joint.
    CHECK(qs::sweep(s, a, b) == doctest::Approx(0.7 * 1.1).epsilon(1e-12));
}

TEST_CASE("edge resolution: the body-motion bound adds states where a long arm swings far") {
    qs::Model arm = qs::toy::planar_arm(1, 1.0, 0.02, 3.0, {});
    const qs::Metric m = qs::metric_for(arm.full_level());
    const qs::SweepBound s = qs::sweep_bound(arm, arm.full_level());
    const double a[1] = {0}, b[1] = {1};
    const qs::EdgeResolution plain(0.1);
    CHECK(plain.segments(m, a, b) == 10);
    // The tip (1.02 from the joint) sweeps 1.02: at most 0.001 per state needs 1020 states.
    const qs::EdgeResolution fine(0.1, s, 0.001);
    CHECK(fine.segments(m, a, b) == 1020);
    // A coarse body bound leaves the metric's step in charge.
    CHECK(qs::EdgeResolution(0.1, s, 10.0).segments(m, a, b) == 10);
    // A wall thinner than the metric step but hit by the swinging tip is found with the bound.
    // Radial, 0.004 thick across the tip's path, between the metric's states at 0.5 and 0.6 rad.
    const double ang = 0.55;
    qs::toy::add_box(arm, {1.0 * std::cos(ang), 1.0 * std::sin(ang), 0}, {0.06, 0.004, 1}, ang);
    qs::NativeChecker native(arm);
    REQUIRE(native.is_free(0, a));
    REQUIRE(native.is_free(0, b));
    qs::MotionValidator<qs::NativeChecker> metric_only(m, 0, plain);
    qs::MotionValidator<qs::NativeChecker> bounded(m, 0, fine);
    CHECK(metric_only.valid(native, a, b));  // the states 0.1 rad apart straddle the wall
    CHECK_FALSE(bounded.valid(native, a, b));
}
