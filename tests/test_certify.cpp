// Certified motions (engine/planner/certify.hpp) against a dense check, on random edges of every
// bundled robot and of generated problems (tests/support/problem_gen.hpp):
// - an edge that the dense check finds colliding is never certified;
// - of the edges the dense check finds free with a margin of 1e-3 of the world's diagonal, at
//   least 95% are certified (the proof is not trivially conservative).
// The dense check: states 1e-5 of the level's extent apart in the metric and no more than 1e-5 of
// the world's diagonal apart in body motion (engine/core/sweep.hpp), judged with FCL's verdicts
// (engine/collision/certified_checker.hpp); "free with a margin": the native checker on the model
// with every shape grown by the margin (a box grown as a box contains its offset, so free there
// means at least the margin clear) finds every such state free.
// Edges: from a random free state towards a uniform sample, 1e-3 to 3e-2 of the extent long, so
// that many pass close to obstacles. Counts scale with QS_TEST_SCALE (the sanitizer pass: 0.1).
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "dsl/frontend.hpp"
#include "engine/collision/certified_checker.hpp"
#include "engine/collision/clearance.hpp"
#include "engine/collision/collision.hpp"
#include "engine/collision/fcl_checker.hpp"
#include "engine/collision/grown_model.hpp"
#include "engine/core/rng.hpp"
#include "engine/core/space.hpp"
#include "engine/core/sweep.hpp"
#include "engine/planner/certify.hpp"
#include "engine/planner/fiber.hpp"
#include "engine/planner/motion.hpp"
#include "tests/support/problem_gen.hpp"
#include "tests/support/problem_run.hpp"

using namespace qs;

namespace {

struct Tally {
    std::size_t edges = 0, colliding = 0, certified_colliding = 0, margin_free = 0, margin_free_certified = 0;
    std::uint64_t cert_states = 0, dense_states = 0;
};

void run_edges(const Model& m, std::size_t edges, std::uint64_t seed, Tally& t) {
    const std::size_t level = m.levels.size() - 1;
    const Level& l = m.full_level();
    const Metric metric = metric_for(l);
    const double diag = norm(m.world_upper - m.world_lower);
    NativeChecker native(m);
    FclChecker fcl(m);
    CertifiedChecker exact(m, fcl);
    const Model wide = grown(m, 1e-3 * diag);
    NativeChecker margin(wide);
    NativeClearance clearance(m);
    EdgeCertifier<NativeClearance> cert(m, metric, level, certify_limits(m, 0));
    const SweepBound sweep = sweep_bound(m, l);
    const EdgeResolution dense(1e-5 * metric.extent, sweep, 1e-5 * diag);
    MotionValidator<CertifiedChecker> exact_motion(metric, level, dense);
    MotionValidator<NativeChecker> margin_motion(metric, level, dense);
    Rng rng(seed);
    std::vector<double> a(l.stride), x(l.stride), b(l.stride);
    std::size_t made = 0, tries = 0;
    while (made < edges && tries < 200 * edges) {
        ++tries;
        sample_uniform(metric, rng, a.data());
        if (!native.is_free(level, a.data())) continue;
        sample_uniform(metric, rng, x.data());
        const double d = distance(metric, a.data(), x.data());
        if (!(d > 0)) continue;
        const double len = metric.extent * (1e-3 + rng.uniform01() * 2.9e-2);
        interpolate(metric, a.data(), x.data(), std::min(1.0, len / d), b.data());
        ++made;
        const bool certified = cert.certify(clearance, a.data(), b.data());
        const bool free = exact_motion.valid(exact, a.data(), b.data());
        ++t.edges;
        if (!free) {
            ++t.colliding;
            if (certified) ++t.certified_colliding;
            continue;
        }
        if (margin.is_free(level, a.data()) && margin_motion.valid(margin, a.data(), b.data())) {
            ++t.margin_free;
            if (certified) ++t.margin_free_certified;
        }
    }
    t.cert_states += cert.states();
    t.dense_states += exact_motion.states();
}

void report(const std::string& what, const Tally& t) {
    MESSAGE(what << ": " << t.edges << " edges, " << t.colliding << " colliding (" << t.certified_colliding
                 << " certified), " << t.margin_free << " free with the margin (" << t.margin_free_certified
                 << " certified); clearance queries per edge "
                 << (t.edges ? static_cast<double>(t.cert_states) / static_cast<double>(t.edges) : 0.0));
    CHECK(t.certified_colliding == 0);
    if (t.margin_free > 0)
        CHECK(static_cast<double>(t.margin_free_certified) >= 0.95 * static_cast<double>(t.margin_free));
}

}  // namespace

TEST_CASE("no colliding edge is certified, and nearly every clearly free one is: bundled robots") {
    Tally all;
    for (const auto& e : std::filesystem::directory_iterator(std::string(QS_SOURCE_DIR) + "/robots")) {
        if (e.path().extension() != ".qs") continue;
        auto compiled = compile_file(e.path().string());
        REQUIRE(compiled.has_value());
        Tally t;
        run_edges(*compiled, static_cast<std::size_t>(gen::scaled(10000)), 11, t);
        report(e.path().filename().string(), t);
        CHECK(t.colliding > 0);    // the edges reach the obstacles
        CHECK(t.margin_free > 0);  // and clear space
        all.edges += t.edges;
    }
    MESSAGE("bundled robots: " << all.edges << " edges in all");
}

TEST_CASE("no colliding edge is certified, and nearly every clearly free one is: generated problems") {
    Tally t;
    const long problems = gen::scaled(90);
    for (long k = 0; k < problems; ++k) {
        const gen::GenProblem p = gen::generate(static_cast<std::uint64_t>(1000 + k), gen::GenOptions{});
        auto compiled = compile_source("gen.qs", gen::to_qs(p));
        REQUIRE(compiled.has_value());
        run_edges(*compiled, 700, static_cast<std::uint64_t>(k + 1), t);
    }
    report("generated problems", t);
}
