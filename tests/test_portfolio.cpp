// Restarts and the sequence portfolio (engine/planner/restart.hpp, portfolio.hpp): the Luby
// schedule, derived seeds, determinism on one thread, the limits of the whole run, threads,
// auto's candidates, and the range and resolution scopes.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <atomic>
#include <set>
#include <vector>

#include "engine/collision/collision.hpp"
#include "engine/collision/fcl_checker.hpp"
#include "engine/planner/motion.hpp"
#include "engine/planner/portfolio.hpp"
#include "engine/planner/qrrt.hpp"
#include "engine/planner/restart.hpp"
#include "engine/planner/sequences.hpp"
#include "tools/scenes/toy_models.hpp"

namespace {

using qs::toy::arm_with_wall;  // four links that must fold around a box: levels R1, R2, full

// One link between two walls; its goal is out of reach.
qs::Model unsolvable() {
    qs::Model m = qs::toy::planar_arm(1, 1.0, 0.03, 2.6, {});
    qs::toy::add_box(m, {1.0, 0.45, 0}, {1.6, 0.1, 1});
    qs::toy::add_box(m, {1.0, -0.45, 0}, {1.6, 0.1, 1});
    m.problem.start = {0};
    m.problem.goal = {1.5};
    m.problem.settings.time_limit = 30;
    return m;
}

std::vector<qs::Sequence> arm_candidates() {
    return {{"R1R2", {0, 1, 2}}, {"R2", {1, 2}}, {"trivial", {2}}};
}

// Plans every job with native planning and FCL re-checks, one checker set per thread.
struct Planner {
    const qs::Model& m;
    std::vector<std::unique_ptr<qs::NativeChecker>> native;
    std::vector<std::unique_ptr<qs::FclChecker>> fcl;

    Planner(const qs::Model& model, unsigned threads) : m(model) {
        for (unsigned t = 0; t < threads; ++t) {
            native.push_back(std::make_unique<qs::NativeChecker>(m));
            fcl.push_back(std::make_unique<qs::FclChecker>(m));
        }
    }
    qs::PlanJob job() {
        return [this](unsigned w, const qs::Sequence& s, const qs::Settings& st, const std::atomic<bool>* stop, std::atomic<bool>* solved) {
            return qs::plan_qrrt(m, s, st, *native[w], *fcl[w], stop, solved);
        };
    }
};

// The winning job alone, run from what the result names (candidate, restart seed, the restart's
// budget) on fresh checkers.
std::vector<double> replay(const qs::Model& m, const std::vector<qs::Sequence>& cands, const qs::Settings& st,
                           const qs::PortfolioResult& r) {
    qs::Settings one = st;
    one.restart = qs::RestartKind::None;
    one.seed = r.run_seed;
    one.iteration_limit = qs::luby_budget(r.restart, st.restart_unit);
    qs::NativeChecker n(m);
    qs::FclChecker f(m);
    return qs::plan_qrrt(m, cands[r.candidate], one, n, f).path;
}

// What `qsplan verify` checks: start to goal, every edge free for FCL at the fine resolution
// and the body-motion bound.
void check_verified(const qs::Model& m, const qs::PlanResult& r) {
    REQUIRE(r.solved);
    const std::size_t full = m.levels.size() - 1;
    const qs::Metric metric = qs::metric_for(m.full_level());
    qs::FclChecker fcl(m);
    const qs::SweepBound sweep = qs::sweep_bound(m, m.full_level());
    const qs::EdgeResolution fine(qs::edge_step(metric, qs::fine_resolution(m.problem.settings.resolution)), sweep,
                                  qs::fine_move(m));
    const auto fault = qs::check_path(fcl, metric, full, r.path, m.problem.start.data(), m.problem.goal.data(), fine);
    CHECK_FALSE(fault.has_value());
}

}  // namespace

TEST_CASE("the Luby sequence and its budgets") {
    const std::uint64_t expect[] = {1, 1, 2, 1, 1, 2, 4, 1, 1, 2, 1, 1, 2, 4, 8, 1, 1, 2, 1, 1, 2, 4, 1, 1, 2, 1, 1, 2, 4, 8, 16};
    for (std::uint64_t i = 0; i < std::size(expect); ++i) CHECK(qs::luby(i + 1) == expect[i]);
    // Every power of two 2^(k-1) first appears at index 2^k - 1.
    for (int k = 1; k < 40; ++k) CHECK(qs::luby((std::uint64_t{1} << k) - 1) == std::uint64_t{1} << (k - 1));
    CHECK(qs::luby_budget(0, 300) == 300);
    CHECK(qs::luby_budget(2, 300) == 600);
    CHECK(qs::luby_budget(6, 300) == 1200);
    CHECK(qs::luby_budget((std::uint64_t{1} << 62) - 2, 1000) == UINT64_MAX);  // saturates
}

TEST_CASE("restart seeds: restart 0 keeps the seed, every other restart gets its own") {
    for (const std::uint64_t seed : {0ULL, 1ULL, 7ULL, 123456789ULL}) {
        CHECK(qs::restart_seed(seed, 0) == seed);
        std::set<std::uint64_t> seen;
        for (std::uint64_t r = 0; r < 1000; ++r) seen.insert(qs::restart_seed(seed, r));
        CHECK(seen.size() == 1000);
    }
    CHECK(qs::restart_seed(1, 5) != qs::restart_seed(2, 5));
}

TEST_CASE("restarts on one thread: the same seed gives the same path, restart and candidate") {
    const qs::Model m = arm_with_wall();
    const auto cands = arm_candidates();
    qs::Settings st = m.problem.settings;
    st.restart = qs::RestartKind::Luby;
    st.restart_unit = 40;  // short enough that some seeds need restarts
    Planner p1(m, 1), p2(m, 1);
    bool restarted = false;
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
        st.seed = seed;
        const auto a = qs::plan_portfolio(cands, st, 1, p1.job());
        const auto b = qs::plan_portfolio(cands, st, 1, p2.job());
        REQUIRE(a.plan.solved);
        check_verified(m, a.plan);
        CHECK(a.plan.path == b.plan.path);
        CHECK(a.plan.iterations == b.plan.iterations);
        CHECK(a.restart == b.restart);
        CHECK(a.candidate == b.candidate);
        CHECK(a.run_seed == qs::restart_seed(seed, a.restart));
        // Jobs go candidate by candidate within a restart.
        CHECK(a.jobs == a.restart * cands.size() + a.candidate + 1);
        restarted = restarted || a.restart > 0;
        CHECK(replay(m, cands, st, a) == a.plan.path);
    }
    CHECK(restarted);
}

TEST_CASE("a restart budget no run reaches is the plain run") {
    const qs::Model m = arm_with_wall();
    const std::vector<qs::Sequence> one = {{"R1R2", {0, 1, 2}}};
    qs::Settings st = m.problem.settings;
    st.seed = 3;
    qs::NativeChecker n(m);
    qs::FclChecker f(m);
    const auto plain = qs::plan_qrrt(m, one[0], st, n, f);
    st.restart = qs::RestartKind::Luby;
    st.restart_unit = 100000000;
    Planner p(m, 1);
    const auto r = qs::plan_portfolio(one, st, 1, p.job());
    REQUIRE(r.plan.solved);
    CHECK(r.restart == 0);
    CHECK(r.plan.path == plain.path);
    CHECK(r.plan.iterations == plain.iterations);
}

TEST_CASE("the iteration and time limits hold for the whole run, not each restart") {
    const qs::Model m = unsolvable();
    const std::vector<qs::Sequence> one = {{"trivial", {static_cast<std::uint16_t>(m.levels.size() - 1)}}};
    qs::Settings st = m.problem.settings;
    st.restart = qs::RestartKind::Luby;
    st.restart_unit = 100;
    st.iteration_limit = 1750;
    Planner p(m, 2);
    const auto r = qs::plan_portfolio(one, st, 1, p.job());
    CHECK_FALSE(r.plan.solved);
    CHECK(r.plan.stop == qs::StopReason::IterationLimit);
    CHECK(r.plan.iterations == 1750);
    CHECK(r.jobs > 5);
    const auto r2 = qs::plan_portfolio(one, st, 2, p.job());
    CHECK(r2.plan.stop == qs::StopReason::IterationLimit);
    CHECK(r2.plan.iterations <= 1750);

    st.iteration_limit = 0;
    st.time_limit = 0.3;
    const auto t = qs::plan_portfolio(one, st, 1, p.job());
    CHECK(t.plan.stop == qs::StopReason::TimeLimit);
    CHECK(t.plan.time_s >= 0.3);
    CHECK(t.plan.time_s < 1.0);
    const auto t2 = qs::plan_portfolio(one, st, 2, p.job());
    CHECK(t2.plan.stop == qs::StopReason::TimeLimit);
    CHECK(t2.plan.time_s < 1.0);

    std::atomic<bool> stop{true};
    st.time_limit = 30;
    CHECK(qs::plan_portfolio(one, st, 1, p.job(), &stop).plan.stop == qs::StopReason::Interrupted);
    CHECK(qs::plan_portfolio(one, st, 2, p.job(), &stop).plan.stop == qs::StopReason::Interrupted);
}

TEST_CASE("two threads: a verified path that its own job replays, the losers stopped at once") {
    const qs::Model m = arm_with_wall();
    const auto cands = arm_candidates();
    qs::Settings st = m.problem.settings;
    st.restart = qs::RestartKind::Luby;
    st.restart_unit = 40;
    Planner p(m, 2);
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
        st.seed = seed;
        const auto r = qs::plan_portfolio(cands, st, 2, p.job());
        REQUIRE(r.plan.solved);
        check_verified(m, r.plan);
        CHECK(r.run_seed == qs::restart_seed(seed, r.restart));
        CHECK(replay(m, cands, st, r) == r.plan.path);
        // Within an iteration of the flag on an idle machine (EXPERIMENTS.md); a loaded machine
        // (CI running suites side by side) may deschedule a thread for tens of ms, hence the slack.
        INFO("stop latency " << r.stop_latency_s << " s");
        CHECK(r.stop_latency_s >= 0);
        CHECK(r.stop_latency_s < 1.0);
    }
    // Without restarts, one job per candidate, each run to its end unless another solves.
    st.restart = qs::RestartKind::None;
    const auto r = qs::plan_portfolio(cands, st, 2, p.job());
    REQUIRE(r.plan.solved);
    check_verified(m, r.plan);
    CHECK(r.restart == 0);
    CHECK(r.jobs <= cands.size());
}

TEST_CASE("auto's candidates: the file's sequences, or the pruned enumeration") {
    qs::Model m = qs::toy::planar_arm(6, 0.4, 0.03, 2.6, {1, 2, 3, 4, 5});  // R1 ... R5, full
    m.problem.start.assign(6, 0);
    m.problem.goal.assign(6, 0.5);
    const auto every = qs::enumerate_sequences(m);
    CHECK(every.size() == 32);
    CHECK(every.front().levels == std::vector<std::uint16_t>{5});
    const auto pruned = qs::pruned_sequences(m);
    // trivial, R1 ... R5 alone, R1 R3 R5, R2 R4, all five.
    REQUIRE(pruned.size() == 9);
    CHECK(pruned[0].levels == std::vector<std::uint16_t>{5});
    CHECK(pruned[1].levels == std::vector<std::uint16_t>{0, 5});
    CHECK(pruned[6].levels == std::vector<std::uint16_t>{0, 2, 4, 5});
    CHECK(pruned[7].levels == std::vector<std::uint16_t>{1, 3, 5});
    CHECK(pruned[8].levels == std::vector<std::uint16_t>{0, 1, 2, 3, 4, 5});
    for (const auto& s : pruned) {
        CHECK(qs::check_sequence(m, s).has_value());
        bool named_alike = false;  // as `qsplan bench` names it
        for (const auto& e : every) named_alike = named_alike || (e.levels == s.levels && e.name == s.name);
        CHECK(named_alike);
    }
    // One named sequence leaves nothing to choose among: the pruned set.
    m.problem.sequences = {{"trivial", {5}}};
    CHECK(qs::auto_candidates(m).size() == pruned.size());
    m.problem.sequences.push_back({"even", {1, 3, 5}});
    REQUIRE(qs::auto_candidates(m).size() == 2);
    CHECK(qs::auto_candidates(m)[1].name == "even");
    m.problem.default_sequence = true;
    CHECK(qs::auto_candidates(m).size() == pruned.size());
}

TEST_CASE("range and resolution: of each level's extent or of the full space's") {
    const qs::Model m = arm_with_wall();
    const qs::Sequence s{"R1R2", {0, 1, 2}};
    qs::Settings st = m.problem.settings;
    const auto level = qs::detail::setup_levels(m, s, st);
    st.range_scope = qs::Scope::Full;
    st.resolution_scope = qs::Scope::Full;
    const auto full = qs::detail::setup_levels(m, s, st);
    const double extent = qs::metric_for(m.full_level()).extent;
    for (std::size_t k = 0; k < 3; ++k) {
        CHECK(full[k].range == doctest::Approx(0.2 * extent));
        CHECK(full[k].step == doctest::Approx(st.resolution * extent));
        CHECK(level[k].range == doctest::Approx(0.2 * level[k].metric.extent));
    }
    CHECK(level[0].range < full[0].range);  // R1's extent is a quarter of R^4's
    // The full level is the same either way, so `qsplan verify` is too.
    CHECK(level[2].range == full[2].range);
    CHECK(level[2].step == full[2].step);
    CHECK(level[2].fine_step == full[2].fine_step);
    st.range_fraction = 0.5;
    CHECK(qs::detail::setup_levels(m, s, st)[0].range == doctest::Approx(0.5 * extent));
    st.range = 0.3;  // absolute wins over any fraction
    CHECK(qs::detail::setup_levels(m, s, st)[0].range == 0.3);
    // Scopes change lower levels' plans only: the trivial sequence plans the same path.
    qs::Settings a = m.problem.settings, b = a;
    b.range_scope = b.resolution_scope = qs::Scope::Full;
    qs::NativeChecker n1(m), n2(m);
    const qs::Sequence t{"trivial", {2}};
    CHECK(qs::plan_qrrt(m, t, a, n1).path == qs::plan_qrrt(m, t, b, n2).path);
}
