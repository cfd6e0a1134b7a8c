// The QRRT planner on toy problems: solutions verified edge by edge with FCL at the fine
// resolution, the level queue, determinism, and every way a run can end.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <numbers>
#include <span>
#include <vector>

#include "engine/core/checker.hpp"
#include "engine/collision/collision.hpp"
#include "engine/collision/fcl_checker.hpp"
#include "engine/planner/motion.hpp"
#include "engine/planner/qrrt.hpp"
#include "tools/scenes/toy_models.hpp"

namespace {

constexpr double kPi = std::numbers::pi;

std::uint64_t fnv1a(const void* data, std::size_t n, std::uint64_t h = 0xcbf29ce484222325ULL) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 0x100000001b3ULL;
    return h;
}

std::uint64_t plan_hash(const qs::PlanResult& r) {
    std::uint64_t h = fnv1a(r.path.data(), r.path.size() * sizeof(double));
    for (const auto& l : r.levels) h = fnv1a(&l.nodes, sizeof l.nodes, h);
    return h;
}

qs::Sequence sequence_of(const qs::Model& m, std::vector<std::uint16_t> levels) {
    qs::Sequence s;
    s.name = "test";
    s.levels = std::move(levels);
    REQUIRE(qs::check_sequence(m, s).has_value());
    return s;
}

qs::Sequence trivial(const qs::Model& m) { return sequence_of(m, {static_cast<std::uint16_t>(m.levels.size() - 1)}); }

// A solved result's path: from start to goal, and every edge free for FCL at the fine
// resolution, i.e. exactly what `qsplan verify` checks.
void check_solution(const qs::Model& m, const qs::PlanResult& r) {
    REQUIRE(r.solved);
    CHECK(r.stop == qs::StopReason::Solved);
    const std::size_t full = m.levels.size() - 1;
    const qs::Metric metric = qs::metric_for(m.full_level());
    REQUIRE(r.stride == metric.stride());
    REQUIRE(r.waypoints() >= 2);
    CHECK(std::vector<double>(r.path.begin(), r.path.begin() + r.stride) == m.problem.start);
    CHECK(std::vector<double>(r.path.end() - r.stride, r.path.end()) == m.problem.goal);
    qs::FclChecker fcl(m);
    REQUIRE(fcl.is_free(full, r.path.data()));
    qs::MotionValidator<qs::FclChecker> fine(metric, full, qs::edge_step(metric, qs::fine_resolution(m.problem.settings.resolution)));
    for (std::size_t k = r.stride; k < r.path.size(); k += r.stride)
        CHECK(fine.valid(fcl, r.path.data() + k - r.stride, r.path.data() + k));
    CHECK(r.path_length <= r.path_length_raw + 1e-12);
    CHECK(r.path_length >= qs::distance(metric, m.problem.start.data(), m.problem.goal.data()) - 1e-12);
}

using qs::toy::arm_with_wall;  // four links that must fold around a box

// A snake (disk base, three links) from x = -2 to x = 2 through a gap 0.4 wide in a wall.
qs::Model snake_through_gap() {
    qs::Model m = qs::toy::planar_snake(3, 0.25, {1});  // R2, SE2, SE2R1, full
    qs::toy::add_box(m, {0, 2.1, 0}, {0.2, 3.8, 1});
    qs::toy::add_box(m, {0, -2.1, 0}, {0.2, 3.8, 1});
    m.problem.start = {-2, 0.5, 0, 0, 0, 0};
    m.problem.goal = {2, -0.5, 0, 0, 0, 0};
    m.problem.settings.time_limit = 30;
    return m;
}

// A spatial snake around a sphere.
qs::Model spatial_around_sphere() {
    qs::Model m = qs::toy::spatial_snake(2, 0.3, {});  // R3, SE3, full
    qs::toy::add_sphere(m, {0, 0, 0}, 0.8);
    m.problem.start = {-1.6, 0, 0, 0, 0, 0, 1, 0, 0};
    m.problem.goal = {1.6, 0, 0, 0, 0, std::sqrt(0.5), std::sqrt(0.5), 0.5, -0.5};
    m.problem.settings.time_limit = 30;
    return m;
}

// Forwards to NativeChecker and raises a stop flag after a given number of checks.
struct StoppingChecker {
    qs::NativeChecker inner;
    std::atomic<bool>* flag;
    std::uint64_t after;
    std::int64_t first_collision(std::size_t level, std::span<const double> configs) {
        const auto r = inner.first_collision(level, configs);
        if (inner.checks() >= after) flag->store(true);
        return r;
    }
    std::uint64_t checks() const { return inner.checks(); }
};
static_assert(qs::CollisionChecker<StoppingChecker>);

}  // namespace

TEST_CASE("the queue grows the level with the fewest nodes; ties go to the higher level") {
    const std::uint64_t a[] = {5, 3, 9};
    CHECK(qs::detail::least_nodes(a, 3) == 1);
    CHECK(qs::detail::least_nodes(a, 1) == 0);
    const std::uint64_t b[] = {4, 4, 4};
    CHECK(qs::detail::least_nodes(b, 3) == 2);
    CHECK(qs::detail::least_nodes(b, 2) == 1);
    const std::uint64_t c[] = {1, 7, 2};
    CHECK(qs::detail::least_nodes(c, 3) == 0);
}

TEST_CASE("check_sequence rejects what QRRT cannot use") {
    const qs::Model m = arm_with_wall();
    qs::Sequence s{"bad", {1, 0, 2}};
    CHECK_FALSE(qs::check_sequence(m, s).has_value());
    s.levels = {0, 1};
    CHECK_FALSE(qs::check_sequence(m, s).has_value());  // does not end with the full robot
    s.levels = {0, 0, 2};
    CHECK_FALSE(qs::check_sequence(m, s).has_value());
    s.levels = {0, 7};
    CHECK_FALSE(qs::check_sequence(m, s).has_value());
    s.levels = {0, 2};
    CHECK(qs::check_sequence(m, s).has_value());
}

TEST_CASE("planar arm around a box: QRRT and plain RRT") {
    const qs::Model m = arm_with_wall();
    qs::NativeChecker native(m);
    REQUIRE(native.is_free(2, m.problem.start.data()));
    REQUIRE(native.is_free(2, m.problem.goal.data()));
    qs::FclChecker fcl(m);
    SUBCASE("QRRT R1 R2 arm, native planning, FCL fine check") {
        const auto r = qs::plan_qrrt(m, sequence_of(m, {0, 1, 2}), m.problem.settings, native, fcl);
        check_solution(m, r);
        REQUIRE(r.levels.size() == 3);
        // The lower levels kept growing after the next level joined.
        CHECK(r.levels[0].nodes + 1 >= r.levels[2].nodes);
        CHECK(r.levels[1].nodes + 1 >= r.levels[2].nodes);
        CHECK(r.collision_checks > 0);
        CHECK(r.bytes_per_node >= 4 * sizeof(double) + 5);
        // The connected path was re-checked once, within the solve time.
        CHECK(r.recheck_time_s > 0);
        CHECK(r.recheck_time_s <= r.time_s - r.simplify_time_s);
        // Shortcutting checked edges (with both checkers: FCL re-checks the shortcut path).
        CHECK(r.simplify_checks > 0);
        CHECK(r.simplify_checks < r.collision_checks);
    }
    SUBCASE("K = 1 (RRT), native checker throughout") {
        const auto r = qs::plan_qrrt(m, trivial(m), m.problem.settings, native);
        check_solution(m, r);
        REQUIRE(r.levels.size() == 1);
        CHECK(r.levels[0].nodes >= 2);
    }
    SUBCASE("FCL only") {
        const auto r = qs::plan_qrrt(m, sequence_of(m, {1, 2}), m.problem.settings, fcl);
        check_solution(m, r);
    }
}

TEST_CASE("planar snake through a gap: R2 SE2 SE2R1 snake and plain RRT") {
    const qs::Model m = snake_through_gap();
    qs::NativeChecker native(m);
    qs::FclChecker fcl(m);
    REQUIRE(native.is_free(3, m.problem.start.data()));
    REQUIRE(native.is_free(3, m.problem.goal.data()));
    SUBCASE("QRRT") {
        const auto r = qs::plan_qrrt(m, sequence_of(m, {0, 1, 2, 3}), m.problem.settings, native, fcl);
        check_solution(m, r);
        CHECK(r.levels.size() == 4);
    }
    SUBCASE("RRT") {
        const auto r = qs::plan_qrrt(m, trivial(m), m.problem.settings, native, fcl);
        check_solution(m, r);
    }
}

TEST_CASE("spatial snake around a sphere: R3 SE3 snake3") {
    const qs::Model m = spatial_around_sphere();
    qs::NativeChecker native(m);
    qs::FclChecker fcl(m);
    REQUIRE(native.is_free(2, m.problem.start.data()));
    REQUIRE(native.is_free(2, m.problem.goal.data()));
    const auto r = qs::plan_qrrt(m, sequence_of(m, {0, 1, 2}), m.problem.settings, native, fcl);
    check_solution(m, r);
    // Rotations stay unit quaternions along the path.
    for (std::size_t k = 0; k < r.path.size(); k += r.stride) {
        const double* q = r.path.data() + k + 3;
        CHECK(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3] == doctest::Approx(1).epsilon(1e-9));
    }
}

TEST_CASE("same model and seed give the same plan bit for bit; another seed another plan") {
    const qs::Model m = arm_with_wall();
    const qs::Sequence s = sequence_of(m, {0, 1, 2});
    qs::NativeChecker c1(m), c2(m), c3(m);
    const auto r1 = qs::plan_qrrt(m, s, m.problem.settings, c1);
    const auto r2 = qs::plan_qrrt(m, s, m.problem.settings, c2);
    REQUIRE(r1.solved);
    CHECK(r1.path == r2.path);
    CHECK(r1.iterations == r2.iterations);
    CHECK(plan_hash(r1) == plan_hash(r2));
    qs::Settings other = m.problem.settings;
    other.seed = 2;
    const auto r3 = qs::plan_qrrt(m, s, other, c3);
    CHECK(plan_hash(r1) != plan_hash(r3));
    // Pinned: a change here means plans changed (planner, sampling, neighbours or checker).
    // Re-pin only for an intended change, and say so in the commit.
    INFO("plan hash " << plan_hash(r1) << ", iterations " << r1.iterations);
    CHECK(plan_hash(r1) == 1231507218574631412ULL);
}

namespace {

// A variant of the settings on arm_with_wall through R1 R2 arm: solved and verified, the same
// plan bit for bit from two checkers, another plan than the defaults'. Returns the plan's hash.
std::uint64_t variant_plan_hash(const qs::Settings& variant) {
    const qs::Model m = arm_with_wall();
    const qs::Sequence s = sequence_of(m, {0, 1, 2});
    qs::NativeChecker c1(m), c2(m), c3(m);
    const auto r1 = qs::plan_qrrt(m, s, variant, c1);
    const auto r2 = qs::plan_qrrt(m, s, variant, c2);
    check_solution(m, r1);
    CHECK(r1.path == r2.path);
    CHECK(r1.iterations == r2.iterations);
    CHECK(plan_hash(r1) == plan_hash(r2));
    CHECK(plan_hash(r1) != plan_hash(qs::plan_qrrt(m, s, m.problem.settings, c3)));
    INFO("plan hash " << plan_hash(r1) << ", iterations " << r1.iterations);
    return plan_hash(r1);
}

}  // namespace

TEST_CASE("edge fiber bases: solved, the same plan bit for bit per seed, another plan than vertex bases") {
    qs::Settings edge = arm_with_wall().problem.settings;
    edge.fiber_base = qs::FiberBase::Edge;
    CHECK(variant_plan_hash(edge) == 11238941293114511763ULL);  // pinned like the vertex plan above
}

TEST_CASE("partial extension keeps the free part of a blocked step, and nothing when none is free") {
    // One link swinging from 0 to pi/2 past a box at 45 degrees; every sample is the goal.
    qs::Model m = qs::toy::planar_arm(1, 1.0, 0.03, 3.0, {});
    qs::toy::add_box(m, {0.5, 0.5, 0}, {0.2, 0.2, 1});
    m.problem.start = {0};
    m.problem.goal = {kPi / 2};
    qs::Settings s = m.problem.settings;
    s.goal_bias = 1;
    s.range = 10;
    s.iteration_limit = 1;
    const qs::Sequence seq = trivial(m);
    qs::NativeChecker c1(m), c2(m), c3(m);
    const auto whole = qs::plan_qrrt(m, seq, s, c1);
    CHECK_FALSE(whole.solved);
    CHECK(whole.levels.back().nodes == 1);  // the blocked step keeps nothing
    s.extend = qs::Extend::Partial;
    const auto partial = qs::plan_qrrt(m, seq, s, c2);
    CHECK_FALSE(partial.solved);
    CHECK(partial.levels.back().nodes == 2);  // its free part, up to the box
    // The next step starts at that node, whose first state already touches the box.
    s.iteration_limit = 2;
    const auto again = qs::plan_qrrt(m, seq, s, c3);
    CHECK(again.levels.back().nodes == 2);
}

TEST_CASE("partial extension: solved and verified, the same plan bit for bit per seed") {
    const qs::Model m = arm_with_wall();
    qs::Settings partial = m.problem.settings;
    partial.extend = qs::Extend::Partial;
    CHECK(variant_plan_hash(partial) == 12145629068456731973ULL);  // pinned like the vertex plan above
    qs::NativeChecker native(m);
    check_solution(m, qs::plan_qrrt(m, trivial(m), partial, native));  // plain RRT too
}

TEST_CASE("--no-simplify keeps the tree path") {
    const qs::Model m = arm_with_wall();
    qs::Settings s = m.problem.settings;
    s.simplify = false;
    qs::NativeChecker native(m);
    const auto r = qs::plan_qrrt(m, sequence_of(m, {0, 1, 2}), s, native);
    check_solution(m, r);
    CHECK(r.path_length == r.path_length_raw);
    CHECK(r.shortcuts == 0);
}

TEST_CASE("limits: iterations, time, stop flag") {
    const qs::Model m = snake_through_gap();
    const qs::Sequence seq = sequence_of(m, {0, 1, 2, 3});
    SUBCASE("iteration limit") {
        qs::Settings s = m.problem.settings;
        s.iteration_limit = 37;
        qs::NativeChecker native(m);
        const auto r = qs::plan_qrrt(m, seq, s, native);
        CHECK_FALSE(r.solved);
        CHECK(r.stop == qs::StopReason::IterationLimit);
        CHECK(r.iterations == 37);
        CHECK(r.path.empty());
    }
    SUBCASE("time limit 0 ends before the first iteration") {
        qs::Settings s = m.problem.settings;
        s.time_limit = 0;
        qs::NativeChecker native(m);
        const auto r = qs::plan_qrrt(m, seq, s, native);
        CHECK_FALSE(r.solved);
        CHECK(r.stop == qs::StopReason::TimeLimit);
        CHECK(r.iterations == 0);
    }
    SUBCASE("stop flag raised during the run") {
        std::atomic<bool> stop{false};
        StoppingChecker checker{qs::NativeChecker(m), &stop, 500};
        const auto r = qs::plan_qrrt(m, seq, m.problem.settings, checker, &stop);
        CHECK_FALSE(r.solved);
        CHECK(r.stop == qs::StopReason::Interrupted);
        CHECK(r.iterations > 0);
        // Noticed at the next iteration: at most one edge's states checked after the flag.
        CHECK(checker.checks() < 500 + 100);
    }
    SUBCASE("stop flag already set") {
        std::atomic<bool> stop{true};
        qs::NativeChecker native(m);
        const auto r = qs::plan_qrrt(m, seq, m.problem.settings, native, &stop);
        CHECK(r.stop == qs::StopReason::Interrupted);
        CHECK(r.iterations == 0);
    }
}

TEST_CASE("an unsolvable problem is reported as not solved") {
    // One link that would have to swing through a wall; its limits forbid going around.
    qs::Model m = qs::toy::planar_arm(1, 1.0, 0.03, 2.0, {});
    qs::toy::add_box(m, {0.6, 0, 0}, {0.6, 0.05, 1});
    m.problem.start = {-1};
    m.problem.goal = {1};
    m.problem.settings.iteration_limit = 2000;
    qs::NativeChecker native(m);
    REQUIRE(native.is_free(0, m.problem.start.data()));
    REQUIRE(native.is_free(0, m.problem.goal.data()));
    const auto r = qs::plan_qrrt(m, trivial(m), m.problem.settings, native);
    CHECK_FALSE(r.solved);
    CHECK(r.stop == qs::StopReason::IterationLimit);
    CHECK(r.path.empty());
    CHECK(r.levels[0].nodes > 10);
}

TEST_CASE("start equal to goal: a one-waypoint path") {
    qs::Model m = arm_with_wall();
    m.problem.goal = m.problem.start;
    qs::NativeChecker native(m);
    const auto r = qs::plan_qrrt(m, sequence_of(m, {0, 1, 2}), m.problem.settings, native);
    CHECK(r.solved);
    CHECK(r.waypoints() == 1);
    CHECK(r.path_length == 0);
}

TEST_CASE("a wall too thin for the planning resolution: tree paths through it are rejected, never returned") {
    // One link, a wall 0.01 thick at 0.5 rad; at resolution 0.05 (steps of 0.3 rad) edges jump
    // over it, at resolution / 10 they do not. Going around is impossible (limits +-3).
    qs::Model m = qs::toy::planar_arm(1, 1.0, 0.02, 3.0, {});
    qs::toy::add_box(m, {0.7 * std::cos(0.5), 0.7 * std::sin(0.5), 0}, {0.3, 0.01, 1}, 0.5);
    m.problem.start = {0};
    m.problem.goal = {1};
    m.problem.settings.resolution = 0.05;
    m.problem.settings.iteration_limit = 3000;
    qs::NativeChecker native(m);
    qs::FclChecker fcl(m);
    const auto r = qs::plan_qrrt(m, trivial(m), m.problem.settings, native, fcl);
    CHECK_FALSE(r.solved);
    CHECK(r.stop == qs::StopReason::IterationLimit);
    CHECK(r.rejected_paths >= 1);
    CHECK(r.killed_nodes >= r.rejected_paths);
    CHECK(r.path.empty());
    CHECK(r.recheck_time_s > 0);  // the rejections' re-checks, though nothing was returned
    CHECK(r.recheck_time_s <= r.time_s);
}
