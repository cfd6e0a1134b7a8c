// The planner's fine checker (engine/collision/certified_checker.hpp) must give FCL's verdicts: on every
// bundled robot, configuration by configuration and batch by batch, and right at contact, where
// the native certificate cannot decide and FCL must.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <cstdio>
#include <filesystem>
#include <random>
#include <vector>

#include "dsl/frontend.hpp"
#include "engine/collision/certified_checker.hpp"
#include "engine/collision/collision.hpp"
#include "engine/collision/fcl_checker.hpp"
#include "engine/planner/qrrt.hpp"
#include "tools/scenes/toy_models.hpp"

using namespace qs;

namespace {

std::vector<toy::NamedModel> bundled_robots() {
    std::vector<toy::NamedModel> robots;
    const std::filesystem::path dir = std::filesystem::path(QS_SOURCE_DIR) / "robots";
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
        if (e.path().extension() != ".qs") continue;
        auto model = compile_file(e.path().string());
        REQUIRE_MESSAGE(model, e.path().string());
        robots.push_back({e.path().stem().string(), std::move(*model)});
    }
    REQUIRE(robots.size() >= 8);
    return robots;
}

}  // namespace

TEST_CASE("the certified checker gives FCL's verdicts on every level of every bundled robot") {
    for (const auto& robot : bundled_robots()) {
        const Model& m = robot.model;
        FclChecker fcl(m), reference(m);
        CertifiedChecker certified(m, fcl);
        std::mt19937_64 rng(17);
        for (std::size_t level = 0; level < m.levels.size(); ++level) {
            const Level& l = m.levels[level];
            const std::size_t n = l.full ? 20000 : 2000;
            std::vector<double> q(l.stride);
            std::size_t colliding = 0, wrong = 0;
            const std::uint64_t referred0 = certified.referred(), checks0 = certified.checks();
            for (std::size_t k = 0; k < n; ++k) {
                toy::random_config(l, rng, q.data());
                const bool hit = !reference.is_free(level, q.data());
                colliding += hit;
                wrong += hit != !certified.is_free(level, q.data());
            }
            const std::uint64_t referred = certified.referred() - referred0;
            std::printf("%-16s %-10s %6zu configs, %6zu colliding, %6llu referred to FCL\n", robot.name.c_str(),
                        l.name.c_str(), n, colliding, static_cast<unsigned long long>(referred));
            CHECK_MESSAGE(wrong == 0, robot.name, " level ", l.name);
            CHECK(certified.checks() - checks0 == n);
            // FCL decides every colliding configuration, and hardly any free one: uniform
            // configurations are almost never within the margin of contact.
            CHECK(referred >= colliding);
            CHECK(referred - colliding <= n / 1000);
        }
    }
}

TEST_CASE("the certified checker's first collision in a batch is FCL's") {
    for (const auto& robot : bundled_robots()) {
        const Model& m = robot.model;
        const std::size_t level = m.levels.size() - 1;
        const Level& l = m.levels[level];
        FclChecker fcl(m), reference(m);
        CertifiedChecker certified(m, fcl);
        std::mt19937_64 rng(23);
        std::vector<double> batch;
        std::size_t some_hit = 0, none_hit = 0;
        for (int trial = 0; trial < 400; ++trial) {
            const std::size_t count = 1 + rng() % 16;
            batch.resize(count * l.stride);
            for (std::size_t c = 0; c < count; ++c) toy::random_config(l, rng, batch.data() + c * l.stride);
            const std::int64_t want = reference.first_collision(level, batch);
            CHECK_MESSAGE(certified.first_collision(level, batch) == want, robot.name, " trial ", trial);
            (want < 0 ? none_hit : some_hit) += 1;
        }
        CHECK(some_hit > 0);
        if (robot.name.rfind("planar_arm", 0) != 0) CHECK(none_hit > 0);  // the arms' wells: nearly all collide
    }
}

TEST_CASE("within the margin of contact FCL decides") {
    // One link of length 1 and radius 0.02 along x at q = 0; a box whose lower face is `gap` above
    // the capsule's top.
    const auto scene = [](double gap) {
        Model m = toy::planar_arm(1, 1.0, 0.02, 3.0, {});
        toy::add_box(m, {0.5, 0.02 + gap + 0.05, 0}, {0.2, 0.1, 1});
        return m;
    };
    const double q[] = {0.0};
    struct Case {
        double gap;
        bool free, referred;
    };
    for (const Case c : {Case{5e-7, true, true}, Case{-5e-7, false, true}, Case{1e-3, true, false}, Case{-1e-3, false, true}}) {
        CAPTURE(c.gap);
        const Model m = scene(c.gap);
        FclChecker fcl(m);
        NativeChecker native(m);
        REQUIRE(fcl.is_free(0, q) == c.free);  // the scene is what it says
        REQUIRE(native.is_free(0, q) == c.free);
        CertifiedChecker certified(m, fcl);
        CHECK(certified.is_free(0, q) == c.free);
        CHECK(certified.referred() == (c.referred ? 1U : 0U));
        CHECK(certified.checks() == 1);
    }
}

TEST_CASE("planning with the certified fine checker: FCL's plans, bit for bit") {
    // The fine checker only re-checks connected paths and the shortcut path; with the same
    // verdicts, the runs are the same, iteration for iteration and coordinate for coordinate.
    for (const char* file : {"planar_arm_5.qs", "kuka_iiwa.qs", "narrow_passage.qs"}) {
        CAPTURE(file);
        auto model = compile_file((std::filesystem::path(QS_SOURCE_DIR) / "robots" / file).string());
        REQUIRE(model);
        const Model& m = *model;
        Settings st = m.problem.settings;
        st.time_limit = 1e6;
        st.iteration_limit = 200000;
        for (std::uint64_t seed : {1, 2, 3}) {
            st.seed = seed;
            NativeChecker native(m);
            FclChecker fcl(m);
            const PlanResult want = plan_qrrt(m, m.problem.sequences.front(), st, native, fcl);
            NativeChecker native2(m);
            FclChecker fcl2(m);
            CertifiedChecker fine(m, fcl2);
            const PlanResult got = plan_qrrt(m, m.problem.sequences.front(), st, native2, fine);
            REQUIRE(want.solved);  // a comparison of two unsolved runs would miss the re-check
            CHECK(got.solved);
            CHECK(got.iterations == want.iterations);
            CHECK(got.collision_checks == want.collision_checks);
            CHECK(got.path == want.path);
            CHECK(got.rejected_paths == want.rejected_paths);
            CHECK(got.shortcuts == want.shortcuts);
            // The re-check's configurations were nearly all certified natively.
            CHECK(fine.checks() > 0);
            CHECK(fine.referred() * 100 <= fine.checks());
        }
    }
}
