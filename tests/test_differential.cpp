// The native checker against the FCL reference over random configurations of every bundled
// robot, in random scenes where about half of the configurations collide, and over configurations
// near the free-space boundary of every level: random configurations collide on some levels
// always (a folded arm in clutter) or never (the KUKA's first links), where a checker that always
// answered one verdict would agree with FCL. Near the boundary, found by bisecting between a free
// and a colliding configuration (FCL's verdicts), about half are free, on every level; a level
// that cannot collide gets a probe obstacle on one of its bodies first.
//
// Tolerance band: the two may disagree only on configurations within kBand of contact, decided
// natively: with every shape grown by kBand (radii + kBand, box half extents + kBand) the native
// checker must report a collision, and with every shape shrunk by kBand it must report none.
// Any other disagreement fails the test. The number of configurations in the band is printed
// (so far always 0: random configurations rarely come within 1e-9 m of contact). The FCL side
// runs GST_LIBCCD with a GJK tolerance of 1e-9; at FCL's default 1e-6 the capsule-box pairs
// below found shallow penetrations that FCL misses (see engine/collision/fcl_checker.cpp).
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "dsl/frontend.hpp"
#include "engine/collision/collision.hpp"
#include "engine/collision/fcl_checker.hpp"
#include "engine/planner/fiber.hpp"
#include "engine/collision/grown_model.hpp"
#include "engine/core/kinematics.hpp"
#include "engine/core/space.hpp"
#include "tools/scenes/toy_models.hpp"

using namespace qs;

namespace {

constexpr double kBand = 1e-9;  // metres

struct Tally {
    std::size_t configs = 0, colliding = 0, band = 0, wrong = 0;
    // Configurations near the free-space boundary (bisection end points) and, of those, how
    // many the native checker calls colliding.
    std::size_t boundary = 0, boundary_colliding = 0;
};

constexpr std::size_t kSeeds = 64;          // free and colliding configurations kept for bisection
constexpr std::size_t kBoundaryPairs = 400;  // bisections per level, two configurations each

// The checkers on one model, and the tally of their comparison on one level.
struct Comparison {
    const Model& m;
    std::size_t level;
    NativeChecker native;
    FclChecker fcl;
    Model big, small;
    NativeChecker native_big, native_small;
    Tally t;
    bool report;
    std::size_t rechecks = 0;

    Comparison(const Model& model, std::size_t lv, FclSolver solver, bool rep)
        : m(model), level(lv), native(model), fcl(model, solver), big(grown(model, kBand)),
          small(grown(model, -kBand)), native_big(big), native_small(small), report(rep) {}

    // Compares the two on q; returns FCL's verdict (true: colliding).
    bool check(const double* q) {
        const bool a = !native.is_free(level, q);
        const bool b = !fcl.is_free(level, q);
        ++t.configs;
        t.colliding += a;
        if (a == b) return b;
        if (!native_big.is_free(level, q) && native_small.is_free(level, q)) {
            ++t.band;
            return b;
        }
        ++t.wrong;
        if (report && t.wrong <= 5) {
            ++rechecks;
            std::string qs;
            for (std::size_t i = 0; i < m.levels[level].stride; ++i) qs += std::to_string(q[i]) + " ";
            const auto c = a ? native.find_contact(level, q) : fcl.find_contact(level, q);
            const std::string what = std::string(": native ") + (a ? "hit" : "free") + ", fcl " +
                                     (b ? "hit" : "free") + (c ? " (" + describe(m, *c) + ")" : std::string());
            MESSAGE("disagreement on ", m.robot_name, " level ", m.levels[level].name, " q = ", qs, what);
        }
        return b;
    }
};

// Compares the checkers on `n` random configurations of `level`, then on 2 * kBoundaryPairs
// near its free-space boundary: from a free configuration f and a colliding one c (FCL's
// verdicts; the random ones, and `free_hints`, configurations of the full level projected down),
// bisects the segment f -> c 3 to 16 times and compares both end points, the last free and the
// first colliding. Returns the tally; no seeds on one side leave the boundary part empty.
Tally compare(const Model& m, std::size_t level, std::size_t n, FclSolver solver, std::uint64_t seed,
              bool report = true, const std::vector<std::vector<double>>& free_hints = {}) {
    Comparison c(m, level, solver, report);
    std::mt19937_64 rng(seed);
    const Level& l = m.levels[level];
    std::vector<double> q(l.stride);
    std::vector<std::vector<double>> free_seeds, hit_seeds;
    for (std::size_t k = 0; k < n; ++k) {
        toy::random_config(l, rng, q.data());
        auto& seeds = c.check(q.data()) ? hit_seeds : free_seeds;
        if (seeds.size() < kSeeds) seeds.push_back(q);
    }
    for (const auto& h : free_hints) {
        project(m.full_level(), l, h.data(), q.data());
        if (c.fcl.is_free(level, q.data()) && free_seeds.size() < 2 * kSeeds) free_seeds.push_back(q);
    }
    std::size_t fcl_checks = 0;
    if (!free_seeds.empty() && !hit_seeds.empty()) {
        const Metric metric = metric_for(l);
        std::vector<double> lo(l.stride), hi(l.stride);
        for (std::size_t p = 0; p < kBoundaryPairs; ++p) {
            const auto& f = free_seeds[rng() % free_seeds.size()];
            const auto& h = hit_seeds[rng() % hit_seeds.size()];
            double a = 0, b = 1;  // f at a is free, h at b collides
            const int steps = 3 + static_cast<int>(rng() % 14);
            for (int i = 0; i < steps; ++i) {
                const double mid = (a + b) / 2;
                interpolate(metric, f.data(), h.data(), mid, q.data());
                ++fcl_checks;
                (c.fcl.is_free(level, q.data()) ? a : b) = mid;
            }
            interpolate(metric, f.data(), h.data(), a, lo.data());
            interpolate(metric, f.data(), h.data(), b, hi.data());
            for (const auto* x : {&lo, &hi}) {
                const std::size_t before = c.t.colliding;
                c.check(x->data());
                ++c.t.boundary;
                c.t.boundary_colliding += c.t.colliding - before;
            }
        }
    }
    // Every configuration was checked once by each (plus the diagnostic re-checks above, and
    // FCL's checks of the hints and of the bisection).
    CHECK(c.native.checks() + c.fcl.checks() == 2 * c.t.configs + c.rechecks + free_hints.size() + fcl_checks);
    return c.t;
}
using Robot = toy::NamedModel;

// A copy of m with a probe obstacle, a sphere (a disk in a plane world) of radius 0.05 centred on
// the last body of `level` in a random configuration: a level that no obstacle reaches (the
// KUKA's first links) then has configurations on both sides of a boundary.
Model with_probe(const Model& m, std::size_t level, std::uint64_t seed) {
    Model probe = m;
    const Level& l = m.levels[level];
    std::mt19937_64 rng(seed);
    std::vector<double> q(l.stride);
    toy::random_config(l, rng, q.data());
    std::vector<Pose> frames(l.links + 1u), poses(l.body_end - l.body_begin);
    body_poses(m, l, q.data(), frames.data(), poses.data());
    REQUIRE(!poses.empty());
    toy::add_sphere(probe, poses.back().pos, 0.05);
    return probe;
}

// Removes the obstacles the configurations `keep_free` (of the full level) hit, so that a
// cluttered scene keeps the problem's start and goal free: seeds for the bisection.
void clear_around(Model& m, const std::vector<std::vector<double>>& keep_free) {
    for (std::size_t level = 0; level < m.levels.size(); ++level) {
        for (const auto& full_q : keep_free) {
            std::vector<double> q(m.levels[level].stride);
            project(m.full_level(), m.levels[level], full_q.data(), q.data());
            for (int guard = 0; guard < 1000; ++guard) {
                FclChecker fcl(m, FclChecker::default_solver);
                const auto c = fcl.find_contact(level, q.data());
                if (!c || c->self) break;
                Obstacles& o = m.obstacles;
                const auto cut = [](auto& v, std::size_t at) { v.erase(v.begin() + static_cast<std::ptrdiff_t>(at)); };
                std::size_t i = c->other;
                if (i < o.box_pose.size()) {
                    cut(o.box_pose, i), cut(o.box_half, i), cut(o.box_name, i);
                } else if ((i -= o.box_pose.size()) < o.sphere_center.size()) {
                    cut(o.sphere_center, i), cut(o.sphere_radius, i), cut(o.sphere_name, i);
                } else {
                    i -= o.sphere_center.size();
                    REQUIRE(i < o.capsule_pose.size());
                    cut(o.capsule_pose, i), cut(o.capsule_half_length, i), cut(o.capsule_radius, i), cut(o.capsule_name, i);
                }
            }
        }
    }
}

// `designed`: the scene was built for a mix of verdicts (the toy scenes), so check that the
// random configurations have one. Every level must have one near its boundary.
void run(const Robot& robot, std::size_t full_configs, std::size_t level_configs, bool designed,
         const std::vector<std::vector<double>>& free_hints = {}) {
    const Model& m = robot.model;
    for (std::size_t level = 0; level < m.levels.size(); ++level) {
        const std::size_t n = m.levels[level].full ? full_configs : level_configs;
        Tally t = compare(m, level, n, FclChecker::default_solver, 100 + level, true, free_hints);
        if (t.boundary == 0 && t.colliding == 0) {
            // Nothing collides (the KUKA's first links turn about their own axes, so their
            // verdict is the same in every configuration): the level is compared again in the
            // scene with a probe obstacle on it, and the two together must have both verdicts.
            const Tally free_part = t;
            t = compare(with_probe(m, level, 300 + level), level, n, FclChecker::default_solver, 200 + level);
            std::printf("%-18s %-10s %7zu configs, all free; with a probe obstacle %zu configs, %5.1f%% colliding, "
                        "%zu wrong\n",
                        robot.name.c_str(), m.levels[level].name.c_str(), free_part.configs, t.configs,
                        100.0 * static_cast<double>(t.colliding) / static_cast<double>(t.configs), t.wrong);
            CHECK_MESSAGE(free_part.wrong + t.wrong == 0, robot.name, " level ", m.levels[level].name);
            const std::size_t all = free_part.configs + t.configs;
            CHECK_MESSAGE(t.colliding > all / 5, robot.name, " level ", m.levels[level].name);
            CHECK_MESSAGE(t.colliding < all * 4 / 5, robot.name, " level ", m.levels[level].name);
            if (t.boundary == 0) continue;
        }
        std::printf("%-18s %-10s %7zu configs, %5.1f%% colliding, %zu in the %.0e m band, %zu wrong; "
                    "%zu near the boundary, %5.1f%% colliding\n",
                    robot.name.c_str(), m.levels[level].name.c_str(), t.configs,
                    100.0 * static_cast<double>(t.colliding) / static_cast<double>(t.configs), t.band, kBand,
                    t.wrong, t.boundary,
                    t.boundary ? 100.0 * static_cast<double>(t.boundary_colliding) / static_cast<double>(t.boundary) : 0.0);
        CHECK_MESSAGE(t.wrong == 0, robot.name, " level ", m.levels[level].name);
        if (designed && m.levels[level].full) {
            // The scenes are built so that the test exercises both verdicts.
            CHECK(t.colliding > t.configs / 5);
            CHECK(t.colliding < t.configs * 4 / 5);
        }
        // Near the boundary, about half of the configurations collide (natively), on every level.
        CHECK_MESSAGE(t.boundary == 2 * kBoundaryPairs, robot.name, " level ", m.levels[level].name,
                      ": no free or no colliding configuration to bisect between");
        CHECK_MESSAGE(t.boundary_colliding > t.boundary * 3 / 10, robot.name, " level ", m.levels[level].name);
        CHECK_MESSAGE(t.boundary_colliding < t.boundary * 7 / 10, robot.name, " level ", m.levels[level].name);
    }
}

}  // namespace

TEST_CASE("native and FCL agree on the toy robots") {
    for (const Robot& r : toy::collision_scenes()) run(r, 100000, 10000, true);
}

TEST_CASE("native and FCL agree on every robots/*.qs file") {
    const std::filesystem::path dir = std::filesystem::path(QS_SOURCE_DIR) / "robots";
    int files = 0, compared = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
        if (e.path().extension() != ".qs") continue;
        ++files;
        auto model = compile_file(e.path().string());
        if (!model) {
            FAIL_CHECK(e.path().string(), " does not compile:\n", render(model.error()));
            continue;
        }
        ++compared;
        // The start and goal are free in the file's scene: seeds for the bisection on every level.
        const std::vector<std::vector<double>> hints = {model->problem.start, model->problem.goal};
        Robot as_is{e.path().stem().string(), *model};
        run(as_is, 100000, 10000, false, hints);
        Robot cluttered{e.path().stem().string() + "+clutter", std::move(*model)};
        toy::scatter_obstacles(cluttered.model, 60, 0.1, 7);
        clear_around(cluttered.model, hints);
        run(cluttered, 20000, 5000, false, hints);
    }
    MESSAGE(compared, " of ", files, " robot files compared");
    CHECK(files >= 9);  // robots/: kuka_iiwa, narrow_passage, five planar arms, two snakes
    CHECK(compared == files);
}

TEST_CASE("the non-default FCL solver, for the record") {
    // Runs the other GJK solver on part of the toy scenes and prints its disagreements; the
    // choice of FclChecker::default_solver rests on these figures (see engine/collision/fcl_checker.cpp).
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
