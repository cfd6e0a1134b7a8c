// Trees, path extraction, length and shortcutting.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <cmath>
#include <span>
#include <vector>

#include "engine/core/checker.hpp"
#include "engine/planner/path.hpp"
#include "engine/core/rng.hpp"
#include "engine/core/space.hpp"
#include "engine/planner/tree.hpp"
#include "tools/scenes/toy_models.hpp"

namespace {

// R^2 (a 2-joint arm's joint space) with a disk obstacle in the joint plane.
struct DiskChecker {
    double cx = 0, cy = 0, r = 0;
    std::uint64_t n = 0;
    std::int64_t first_collision(std::size_t, std::span<const double> configs) {
        for (std::size_t c = 0; 2 * c < configs.size(); ++c) {
            ++n;
            const double dx = configs[2 * c] - cx, dy = configs[2 * c + 1] - cy;
            if (dx * dx + dy * dy <= r * r) return static_cast<std::int64_t>(c);
        }
        return -1;
    }
    std::uint64_t checks() const { return n; }
};
static_assert(qs::CollisionChecker<DiskChecker>);

qs::Metric plane_metric() {
    static const qs::Model arm = qs::toy::planar_arm(2, 0.5, 0.02, 3, {});
    return qs::metric_for(arm.full_level());
}

}  // namespace

TEST_CASE("tree: nodes append, paths run root to node") {
    qs::Tree t(2, 4);
    const double p[5][2] = {{0, 0}, {1, 0}, {1, 1}, {2, 0}, {1, 2}};
    CHECK(t.add(p[0], qs::kNoParent) == 0);
    CHECK(t.add(p[1], 0) == 1);
    CHECK(t.add(p[2], 1) == 2);
    CHECK(t.add(p[3], 1) == 3);
    CHECK(t.add(p[4], 2) == 4);
    std::vector<double> path;
    qs::extract_path(t, 4, path);
    CHECK(path == std::vector<double>{0, 0, 1, 0, 1, 1, 1, 2});
    qs::extract_path(t, 0, path);
    CHECK(path == std::vector<double>{0, 0});
    const qs::Metric m = plane_metric();
    qs::extract_path(t, 4, path);
    CHECK(qs::path_length(m, path) == doctest::Approx(3));
    CHECK(t.memory_bytes() == 5 * (2 * sizeof(double) + 5));
}

TEST_CASE("tree: killing a node kills exactly its subtree") {
    qs::Tree t(1, 8);
    const double x = 0;
    t.add(&x, qs::kNoParent);        // 0
    t.add(&x, 0);                    // 1
    t.add(&x, 0);                    // 2
    t.add(&x, 1);                    // 3
    t.add(&x, 2);                    // 4
    t.add(&x, 3);                    // 5
    t.add(&x, 4);                    // 6
    std::vector<std::uint32_t> killed;
    CHECK(t.kill_subtree(1, [&](std::uint32_t n) { killed.push_back(n); }) == 3);
    CHECK(killed == std::vector<std::uint32_t>{1, 3, 5});
    for (std::uint32_t n : {0u, 2u, 4u, 6u}) CHECK_FALSE(t.dead(n));
    CHECK(t.live() == 4);
    CHECK(t.size() == 7);
    // A second kill of the same subtree reports nothing new.
    CHECK(t.kill_subtree(3, [](std::uint32_t) {}) == 0);
}

TEST_CASE("shortcut: free space straightens a detour; endpoints stay") {
    const qs::Metric m = plane_metric();
    DiskChecker free_space;
    qs::MotionValidator<DiskChecker> motion(m, 0, 0.001 * m.extent);
    std::vector<double> path = {0, 0, 0, 1, 1, 1, 1, 0, 2, 0, 2, -1, 3, -1, 3, 0};
    const double before = qs::path_length(m, path);
    qs::Rng rng(5);
    const auto st = qs::shortcut(m, motion, free_space, path, rng);
    CHECK(st.accepted > 0);
    const double after = qs::path_length(m, path);
    CHECK(after < 0.6 * before);
    CHECK(after >= 3.0 - 1e-12);  // never below the straight line
    CHECK(path[0] == 0);
    CHECK(path[1] == 0);
    CHECK(path[path.size() - 2] == 3);
    CHECK(path[path.size() - 1] == 0);
}

TEST_CASE("shortcut: every edge of the result is valid, and the same seed gives the same path") {
    const qs::Metric m = plane_metric();
    DiskChecker disk{1.5, 0, 0.5};
    qs::MotionValidator<DiskChecker> motion(m, 0, 0.001 * m.extent);
    // Around the disk through (1.5, 1): valid, with room to cut corners but not through the disk.
    const std::vector<double> start = {0, 0, 0.5, 0.9, 1.5, 1.0, 2.5, 0.9, 3, 0};
    for (std::size_t k = 2; k < start.size(); k += 2) REQUIRE(motion.valid(disk, &start[k - 2], &start[k]));
    std::vector<double> p1 = start, p2 = start;
    qs::Rng r1(9), r2(9);
    qs::shortcut(m, motion, disk, p1, r1);
    qs::shortcut(m, motion, disk, p2, r2);
    CHECK(p1 == p2);
    CHECK(qs::path_length(m, p1) <= qs::path_length(m, start));
    qs::MotionValidator<DiskChecker> finer(m, 0, 0.001 * m.extent);
    for (std::size_t k = 2; k < p1.size(); k += 2) CHECK(finer.valid(disk, &p1[k - 2], &p1[k]));
    // Shorter than the detour but it still goes around: no straight line through the disk.
    CHECK(qs::path_length(m, p1) > 3.0 + 0.1);
}

TEST_CASE("shortcut: a one-edge path is left alone") {
    const qs::Metric m = plane_metric();
    DiskChecker free_space;
    qs::MotionValidator<DiskChecker> motion(m, 0, 0.01);
    std::vector<double> path = {0, 0, 1, 1};
    qs::Rng rng(1);
    const auto st = qs::shortcut(m, motion, free_space, path, rng);
    CHECK(st.attempts == 0);
    CHECK(path == std::vector<double>{0, 0, 1, 1});
}
