// The trees file's pieces (tools/common/tree_sample.hpp, trees_json.hpp): sampling keeps a set
// closed under parents within its bound, and a written file reads back as it was drawn.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "engine/core/kinematics.hpp"
#include "engine/core/rng.hpp"
#include "engine/planner/tree.hpp"
#include "tools/scenes/toy_models.hpp"
#include "tools/common/tree_sample.hpp"
#include "tools/common/trees_json.hpp"

namespace {

// A random tree of `n` nodes (stride 2), each attached to a uniformly chosen earlier node, with
// the subtrees of `kills` random nodes killed as the planner kills them.
qs::Tree random_tree(std::size_t n, int kills, std::uint64_t seed) {
    qs::Tree t(2, n);
    qs::Rng rng(seed);
    for (std::size_t i = 0; i < n; ++i) {
        const double q[2] = {rng.uniform01(), rng.uniform01()};
        t.add(q, i == 0 ? qs::kNoParent : static_cast<std::uint32_t>(rng.below(i)));
    }
    for (int k = 0; k < kills; ++k) t.kill_subtree(static_cast<std::uint32_t>(1 + rng.below(n - 1)), [](std::uint32_t) {});
    return t;
}

void check_closed(const qs::TreeView& v, const std::vector<std::uint32_t>& kept) {
    std::vector<std::uint8_t> in(v.size(), 0);
    for (std::size_t i = 0; i < kept.size(); ++i) {
        if (i) REQUIRE(kept[i - 1] < kept[i]);  // ascending
        in[kept[i]] = 1;
    }
    REQUIRE(!kept.empty());
    CHECK(kept.front() == 0);  // the root
    for (const std::uint32_t n : kept) {
        CHECK(v.dead[n] == 0);
        if (n != 0) CHECK(in[v.parents[n]] == 1);
    }
}

}  // namespace

TEST_CASE("a small tree is kept whole, dead nodes left out") {
    const qs::Tree t = random_tree(300, 3, 7);
    const auto kept = qs::sample_tree(t.view(), 2000);
    CHECK(kept.size() == t.live());
    CHECK(t.live() < 300);  // the kills took something: the check below means something
    check_closed(t.view(), kept);
}

TEST_CASE("a large tree keeps at most N nodes, closed under parents, the same ones every time") {
    const qs::Tree t = random_tree(50000, 5, 11);
    for (const std::size_t n : {1UL, 2UL, 17UL, 2000UL, 20000UL}) {
        INFO("max " << n);
        const auto kept = qs::sample_tree(t.view(), n);
        CHECK(kept.size() <= n);
        CHECK(kept.size() >= n * 9 / 10);  // the budget is used, not wasted on one branch
        check_closed(t.view(), kept);
        CHECK(kept == qs::sample_tree(t.view(), n));
    }
    // The kept nodes reach the tree's leaves: some of the newest tenth of the nodes (leaves, most
    // of them) are among them, where the oldest 2000 nodes would hold none.
    const auto kept = qs::sample_tree(t.view(), 2000);
    CHECK(std::count_if(kept.begin(), kept.end(), [](std::uint32_t n) { return n >= 45000; }) > 20);
}

TEST_CASE("a drawn tree is written and read back; a node sits at its last body or base") {
    const qs::Model arm = qs::toy::planar_arm(3, 0.5, 0.05, 2.5, {1});
    const qs::Level& full = arm.full_level();
    qs::Tree t(full.stride, 16);
    qs::Rng rng(3);
    for (int i = 0; i < 40; ++i) {
        double q[3];
        for (double& c : q) c = rng.uniform(-2, 2);
        t.add(q, i == 0 ? qs::kNoParent : static_cast<std::uint32_t>(rng.below(static_cast<std::uint64_t>(i))));
    }
    const std::uint16_t level = static_cast<std::uint16_t>(arm.levels.size() - 1);
    const qs::cli::TreeDrawing d = qs::cli::draw_tree(arm, level, t.view(), 10);
    REQUIRE(d.size() <= 10);
    CHECK(d.nodes == 40);
    CHECK(qs::cli::tree_point(arm) == qs::cli::TreePoint::LastBody);
    CHECK(d.parents[0] == -1);
    // Node 0 is the root: its point is the last body's origin at the root's configuration.
    std::vector<qs::Pose> frames(full.links + 1u), bodies(full.body_end - full.body_begin);
    qs::body_poses(arm, full, t.config(0), frames.data(), bodies.data());
    CHECK(d.positions[0] == doctest::Approx(bodies.back().pos.x).epsilon(1e-4));
    CHECK(d.positions[1] == doctest::Approx(bodies.back().pos.y).epsilon(1e-4));

    const std::string file = (std::filesystem::temp_directory_path() / ("qs-trees-" + std::to_string(::getpid()) + ".json")).string();
    // A level the run never reached: no nodes, which reads back as none.
    const qs::Tree never(arm.levels[0].stride, 1);
    const qs::cli::TreeDrawing empty = qs::cli::draw_tree(arm, 0, never.view(), 10);
    CHECK(empty.size() == 0);
    std::ofstream(file) << qs::cli::trees_json(arm, "arm.qs", 10, {empty, d});
    auto back = qs::cli::load_trees_json(file, arm);
    std::filesystem::remove(file);
    REQUIRE_MESSAGE(back.has_value(), (back ? "" : back.error()));
    REQUIRE(back->size() == 2);
    CHECK((*back)[0].size() == 0);
    CHECK((*back)[0].level == 0);
    CHECK((*back)[1].name == full.name);
    CHECK((*back)[1].level == level);
    CHECK((*back)[1].parents == d.parents);
    CHECK((*back)[1].positions == d.positions);
    CHECK((*back)[1].nodes == 40);
}
