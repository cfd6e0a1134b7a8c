// The native checker against the FCL reference over random configurations of every bundled
// robot, in random scenes where about half of the configurations collide.
//
// Tolerance band: the two may disagree only on configurations within kBand of contact, decided
// natively: with every shape grown by kBand (radii + kBand, box half extents + kBand) the native
// checker must report a collision, and with every shape shrunk by kBand it must report none.
// Any other disagreement fails the test. The number of configurations in the band is printed
// (so far always 0: random configurations rarely come within 1e-9 m of contact). The FCL side
// runs GST_LIBCCD with a GJK tolerance of 1e-9; at FCL's default 1e-6 the capsule-box pairs
// below found shallow penetrations that FCL misses (see engine/fcl_checker.cpp).
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "dsl/frontend.hpp"
#include "engine/collision.hpp"
#include "engine/fcl_checker.hpp"
#include "engine/grown_model.hpp"
#include "tests/support/toy_models.hpp"

using namespace qs;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kBand = 1e-9;  // metres

struct Tally {
    std::size_t configs = 0, colliding = 0, band = 0, wrong = 0;
};

// Compares the checkers on `n` configurations of `level`; returns the tally.
Tally compare(const Model& m, std::size_t level, std::size_t n, FclSolver solver, std::uint64_t seed,
              bool report = true) {
    NativeChecker native(m);
    FclChecker fcl(m, solver);
    const Model big = grown(m, kBand), small = grown(m, -kBand);
    NativeChecker native_big(big), native_small(small);
    std::mt19937_64 rng(seed);
    const Level& l = m.levels[level];
    std::vector<double> q(l.stride);
    Tally t;
    for (std::size_t k = 0; k < n; ++k) {
        toy::random_config(l, rng, q.data());
        const bool a = !native.is_free(level, q.data());
        const bool b = !fcl.is_free(level, q.data());
        ++t.configs;
        t.colliding += a;
        if (a == b) continue;
        if (!native_big.is_free(level, q.data()) && native_small.is_free(level, q.data())) {
            ++t.band;
            continue;
        }
        ++t.wrong;
        if (report && t.wrong <= 5) {
            std::string qs;
            for (double v : q) qs += std::to_string(v) + " ";
            const auto c = a ? native.find_contact(level, q.data()) : fcl.find_contact(level, q.data());
            const std::string what = std::string(": native ") + (a ? "hit" : "free") + ", fcl " +
                                     (b ? "hit" : "free") + (c ? " (" + describe(m, *c) + ")" : std::string());
            MESSAGE("disagreement on ", m.robot_name, " level ", l.name, " q = ", qs, what);
        }
    }
    // Every configuration was checked once by each (plus the diagnostic re-checks above).
    CHECK(native.checks() + fcl.checks() == 2 * n + std::min<std::size_t>(t.wrong, 5));
    return t;
}

using Robot = toy::NamedModel;

// `designed`: the scene was built for a mix of verdicts (the toy scenes), so check that it has one.
void run(const Robot& robot, std::size_t full_configs, std::size_t level_configs, bool designed) {
    const Model& m = robot.model;
    for (std::size_t level = 0; level < m.levels.size(); ++level) {
        const std::size_t n = m.levels[level].full ? full_configs : level_configs;
        const Tally t = compare(m, level, n, FclChecker::default_solver, 100 + level);
        std::printf("%-18s %-10s %7zu configs, %5.1f%% colliding, %zu in the %.0e m band, %zu wrong\n",
                    robot.name.c_str(), m.levels[level].name.c_str(), t.configs,
                    100.0 * static_cast<double>(t.colliding) / static_cast<double>(t.configs), t.band, kBand,
                    t.wrong);
        CHECK_MESSAGE(t.wrong == 0, robot.name, " level ", m.levels[level].name);
        if (designed && m.levels[level].full) {
            // The scenes are built so that the test exercises both verdicts.
            CHECK(t.colliding > t.configs / 5);
            CHECK(t.colliding < t.configs * 4 / 5);
        }
    }
}

}  // namespace

TEST_CASE("native and FCL agree on the toy robots") {
    for (const Robot& r : toy::collision_scenes()) run(r, 100000, 10000, true);
}

TEST_CASE("native and FCL agree on every robots/*.qs file") {
    const std::filesystem::path dir = std::filesystem::path(QS_SOURCE_DIR) / "robots";
    int files = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
        if (e.path().extension() != ".qs") continue;
        auto model = compile_file(e.path().string());
        if (!model) {
            // The front end's own tests own its diagnostics; say so here and move on.
            MESSAGE("skipping ", e.path().string(), ": does not compile:\n", render(model.error()));
            continue;
        }
        ++files;
        Robot as_is{e.path().stem().string(), *model};
        run(as_is, 100000, 10000, false);
        Robot cluttered{e.path().stem().string() + "+clutter", std::move(*model)};
        toy::scatter_obstacles(cluttered.model, 60, 0.1, 7);
        run(cluttered, 20000, 5000, false);
    }
    MESSAGE(files, " robot files compared");
}

TEST_CASE("the non-default FCL solver, for the record") {
    // Runs the other GJK solver on part of the toy scenes and prints its disagreements; the
    // choice of FclChecker::default_solver rests on these figures (see engine/fcl_checker.cpp).
    const FclSolver other = FclChecker::default_solver == FclSolver::Libccd ? FclSolver::Indep : FclSolver::Libccd;
    for (const Robot& r : toy::collision_scenes()) {
        const Tally t = compare(r.model, r.model.levels.size() - 1, 20000, other, 999, false);
        std::printf("other solver (%s) %-18s %zu configs, %zu in band, %zu wrong\n",
                    other == FclSolver::Indep ? "GST_INDEP" : "GST_LIBCCD", r.name.c_str(), t.configs, t.band, t.wrong);
    }
}

namespace {

// One robot body (a capsule placed by chain.base_pose) against one box, at a given scale.
Model single_pair_model(Vec3 box_half, const Mat3& box_rot, double half_length, double radius) {
    Model m;
    m.world = WorldKind::Space;
    m.robot_name = "probe";
    Pose bp;
    bp.rot = box_rot;
    m.obstacles.box_pose.push_back(bp);
    m.obstacles.box_half.push_back(box_half);
    m.obstacles.box_name.push_back("box");
    m.bodies.frame.push_back(0);
    m.bodies.kind.push_back(ShapeKind::Capsule);
    m.bodies.local.push_back({});
    m.bodies.half.push_back({half_length, 0, 0});
    m.bodies.radius.push_back(radius);
    m.bodies.name.push_back("probe");
    Level l;
    l.name = "probe";
    l.full = true;
    l.body_end = 1;
    m.levels.push_back(l);
    return m;
}

}  // namespace

TEST_CASE("capsule-box pairs: native against both FCL solvers, over scales") {
    // FCL issues #589, #568 and #31 report wrong capsule-box verdicts: capsule-box is the pair
    // FCL sends through GJK, so this is where the choice of solver shows.
    std::mt19937_64 rng(21);
    std::uniform_real_distribution<double> u(-1, 1), h(0.05, 1), len(0, 1.5), rad(0, 0.8);
    std::size_t wrong[2] = {0, 0}, band[2] = {0, 0}, hits = 0, total = 0;
    for (double scale : {0.01, 1.0, 50.0}) {
        const double eps = kBand * std::max(1.0, scale);
        for (int b = 0; b < 40; ++b) {
            const Vec3 half{scale * h(rng), scale * h(rng), scale * h(rng)};
            const double hl = b % 5 == 0 ? 0.0 : scale * len(rng);
            const double r = b % 4 == 0 ? 0.0 : scale * rad(rng);
            Model m = single_pair_model(half, toy::random_rotation(rng), hl, r);
            const Model big = grown(m, eps), small = grown(m, -eps);
            NativeChecker native(m), native_big(big), native_small(small);
            FclChecker ccd(m, FclSolver::Libccd), indep(m, FclSolver::Indep);
            for (int k = 0; k < 1500; ++k) {
                m.chain.base_pose.pos = {1.4 * scale * u(rng), 1.4 * scale * u(rng), 1.4 * scale * u(rng)};
                m.chain.base_pose.rot = toy::random_rotation(rng);
                Model* all[3] = {&m, const_cast<Model*>(&big), const_cast<Model*>(&small)};
                for (Model* x : all) x->chain.base_pose = m.chain.base_pose;
                const bool a = !native.is_free(0, nullptr);
                const bool in_band = !native_big.is_free(0, nullptr) && native_small.is_free(0, nullptr);
                const bool f[2] = {!ccd.is_free(0, nullptr), !indep.is_free(0, nullptr)};
                ++total;
                hits += a;
                for (int s = 0; s < 2; ++s)
                    if (f[s] != a) ++(in_band ? band[s] : wrong[s]);
            }
        }
    }
    std::printf("capsule-box pairs: %zu, %zu colliding; GST_LIBCCD %zu wrong (%zu in band), "
                "GST_INDEP %zu wrong (%zu in band)\n",
                total, hits, wrong[0], band[0], wrong[1], band[1]);
    CHECK(hits > total / 5);
    CHECK(hits < total * 4 / 5);
    const int chosen = FclChecker::default_solver == FclSolver::Libccd ? 0 : 1;
    CHECK(wrong[chosen] == 0);
}
