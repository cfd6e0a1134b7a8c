#pragma once
// One OMPL planning run on a qsplan model, with any checker that has qsplan's checker interface
// (is_free(level, q), checks()): qs::FclChecker, qs::NativeChecker, or a test double.
//
// Same problem as qsplan: the same levels (tools/ompl/spaces.hpp), start and goal (a GoalState
// with OMPL's default threshold), range, goal bias, validity resolution as a fraction of each
// level's extent; the time and iteration limits come with the options (qsplan_ompl takes them
// from the file unless --time / --iterations say otherwise). Run it once per process: a QRRT instance leaks
// its level hierarchy and keeps a static level counter, and ompl::RNG::setSeed only takes effect
// before the first RNG exists (call seed_ompl first thing in main).
#include <malloc.h>
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/util/Exception.h>
#include <ompl/util/RandomNumbers.h>

#include "engine/core/expected.hpp"
#include "engine/core/model.hpp"
#include "tools/ompl/planners.hpp"
#include "tools/ompl/spaces.hpp"

namespace qs::ompl_bridge {

enum class PlannerKind : std::uint8_t { Qrrt, Rrt, RrtConnect };

struct RunOptions {
    PlannerKind planner = PlannerKind::Qrrt;
    std::vector<std::uint16_t> levels;  // qsplan level indices, smallest first, full last
    double time_limit = 60;             // seconds
    std::uint64_t iteration_limit = 0;  // 0: none; counts evaluations of the termination condition
    bool simplify = true;               // OMPL's shortcutPath on the solution, timed apart
    std::size_t memory_probe_nodes = 0; // > 0: grow to this many nodes towards no goal, measure heap
    std::uint32_t vertex_rng_seed = 0;  // QRRT: > 0 seeds each level's vertex RNG apart (0: OMPL's)
};

struct RunResult {
    bool solved = false;
    double time_s = 0;                  // planner solve() only
    std::uint64_t validity_checks = 0;  // during solve(), through the checker
    std::uint64_t nodes = 0;            // tree vertices, all levels
    std::vector<std::uint64_t> nodes_per_level;
    std::vector<double> range_per_level;  // the range each level's planner used
    double raw_path_length = 0;         // as the planner returned it
    double path_length = 0;             // after simplification (= raw when off)
    double simplify_s = 0;
    std::uint64_t simplify_checks = 0;
    std::vector<std::vector<double>> path;  // full-level storage coordinates
    // --memory-probe: heap and peak RSS growth over the solve, in bytes.
    std::int64_t heap_delta_bytes = 0;
    std::int64_t rss_delta_bytes = 0;
};

// OMPL ignores a seed of 0 and takes 32 bits.
[[nodiscard]] inline Expected<void, std::string> seed_ompl(std::uint64_t seed) {
    if (seed == 0 || seed > 0xffffffffULL)
        return fail("seed " + std::to_string(seed) + ": OMPL needs a seed in 1..4294967295");
    ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(seed));
    return {};
}

[[nodiscard]] inline std::int64_t heap_in_use() {
    const struct mallinfo2 mi = mallinfo2();
    return static_cast<std::int64_t>(mi.uordblks + mi.hblkhd);
}

[[nodiscard]] inline std::int64_t peak_rss_bytes() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return static_cast<std::int64_t>(usage.ru_maxrss) * 1024;
}

// Converts the OMPL state of one level to its storage coordinates and asks the qsplan checker.
template <class Checker>
class LevelValidity final : public ompl::base::StateValidityChecker {
public:
    LevelValidity(ompl::base::SpaceInformation* si, const Level& level, std::size_t index, Checker& checker)
        : StateValidityChecker(si), level_(&level), index_(index), checker_(&checker), q_(level.stride) {}

    bool isValid(const ompl::base::State* state) const override {
        to_storage(*level_, state, q_.data());
        return checker_->is_free(index_, q_.data());
    }

private:
    const Level* level_;
    std::size_t index_;
    Checker* checker_;
    mutable std::vector<double> q_;  // OMPL's geometric planners check from one thread
};

namespace detail {

inline void normalise_quaternion(const Level& level, std::vector<double>& q) {
    if (level.base != BaseMode::SE3) return;
    const double n = std::sqrt(q[3] * q[3] + q[4] * q[4] + q[5] * q[5] + q[6] * q[6]);
    for (int i = 3; i < 7; ++i) q[static_cast<std::size_t>(i)] /= n;
}

template <class Checker>
Expected<RunResult, std::string> run(const Model& model, Checker& checker, const RunOptions& options) {
    namespace ob = ompl::base;
    namespace og = ompl::geometric;
    const Settings& settings = model.problem.settings;
    if (options.levels.empty() || !model.levels[options.levels.back()].full)
        return fail(std::string("the level list must end with the full robot"));
    if (options.planner != PlannerKind::Qrrt && options.levels.size() != 1)
        return fail(std::string("RRT and RRT-Connect plan on the full space only"));
    if (auto ok = check_sequence(model, options.levels); !ok) return fail(ok.error());

    std::vector<ob::SpaceInformationPtr> spaces;
    for (auto index : options.levels) {
        const Level& level = model.levels[index];
        auto space = make_space(model, level);
        if (!space) return fail(space.error());
        auto si = std::make_shared<ob::SpaceInformation>(*space);
        si->setStateValidityChecker(std::make_shared<LevelValidity<Checker>>(si.get(), level, index, checker));
        si->setStateValidityCheckingResolution(settings.resolution);
        si->setup();
        spaces.push_back(si);
    }
    const Level& full = model.full_level();
    const ob::SpaceInformationPtr& full_si = spaces.back();

    std::vector<double> start = model.problem.start, goal = model.problem.goal;
    if (start.size() != full.stride || goal.size() != full.stride)
        return fail("start and goal need " + std::to_string(full.stride) + " storage coordinates");
    normalise_quaternion(full, start);
    normalise_quaternion(full, goal);
    ob::State* s = full_si->allocState();
    ob::State* g = full_si->allocState();
    from_storage(full, start.data(), s);
    from_storage(full, goal.data(), g);
    if (!full_si->satisfiesBounds(s)) return fail(std::string("the start is out of bounds"));
    if (!full_si->satisfiesBounds(g)) return fail(std::string("the goal is out of bounds"));
    if (!full_si->isValid(s)) return fail(std::string("the start is in collision"));
    if (options.memory_probe_nodes == 0 && !full_si->isValid(g))
        return fail(std::string("the goal is in collision"));
    auto pdef = std::make_shared<ob::ProblemDefinition>(full_si);
    pdef->setStartAndGoalStates(s, g);
    full_si->freeState(s);
    full_si->freeState(g);

    // The probe grows a tree that never reaches its goal: goal bias 0, and a goal that is only
    // met by an exact hit.
    const double goal_bias = options.memory_probe_nodes > 0 ? 0.0 : settings.goal_bias;
    std::shared_ptr<ob::Planner> planner;
    std::function<std::size_t()> tree_size;
    std::shared_ptr<CountingQrrt> qrrt;
    switch (options.planner) {
        case PlannerKind::Rrt: {
            auto p = std::make_shared<CountingRrt>(full_si);
            p->setRange(settings.range);
            p->setGoalBias(goal_bias);
            tree_size = [p] { return p->tree_size(); };
            planner = p;
            break;
        }
        case PlannerKind::RrtConnect: {
            auto p = std::make_shared<CountingRrtConnect>(full_si);
            p->setRange(settings.range);
            tree_size = [p] { return p->tree_size(); };
            planner = p;
            break;
        }
        case PlannerKind::Qrrt: {
            qrrt = std::make_shared<CountingQrrt>(spaces);
            qrrt->configure(settings.range, goal_bias);
            if (options.vertex_rng_seed > 0) qrrt->seed_vertex_rngs(options.vertex_rng_seed);
            tree_size = [q = qrrt.get()] { return q->tree_size(); };
            planner = qrrt;
            break;
        }
    }
    planner->setProblemDefinition(pdef);
    planner->setup();

    ob::PlannerTerminationCondition ptc = ob::timedPlannerTerminationCondition(options.time_limit);
    std::uint64_t evaluations = 0;
    if (options.iteration_limit > 0 || options.memory_probe_nodes > 0) {
        const std::uint64_t limit = options.iteration_limit;
        const std::size_t nodes = options.memory_probe_nodes;
        ptc = ob::plannerOrTerminationCondition(ptc, ob::PlannerTerminationCondition([&evaluations, &tree_size, limit, nodes] {
            if (limit > 0 && ++evaluations > limit) return true;
            return nodes > 0 && tree_size() >= nodes;
        }));
    }

    RunResult r;
    const std::uint64_t checks0 = checker.checks();
    const std::int64_t heap0 = heap_in_use(), rss0 = peak_rss_bytes();
    const auto t0 = std::chrono::steady_clock::now();
    const ob::PlannerStatus status = planner->solve(ptc);
    const auto t1 = std::chrono::steady_clock::now();
    r.heap_delta_bytes = heap_in_use() - heap0;
    r.rss_delta_bytes = peak_rss_bytes() - rss0;
    r.time_s = std::chrono::duration<double>(t1 - t0).count();
    r.validity_checks = checker.checks() - checks0;
    r.nodes = tree_size();
    if (qrrt) {
        for (auto n : qrrt->level_sizes()) r.nodes_per_level.push_back(n);
        for (std::size_t k = 0; k < spaces.size(); ++k) r.range_per_level.push_back(qrrt->level_range(k));
    } else {
        r.nodes_per_level.push_back(r.nodes);
        r.range_per_level.push_back(options.planner == PlannerKind::Rrt
                                        ? std::static_pointer_cast<CountingRrt>(planner)->getRange()
                                        : std::static_pointer_cast<CountingRrtConnect>(planner)->getRange());
    }
    r.solved = status == ob::PlannerStatus::EXACT_SOLUTION && pdef->hasExactSolution();
    if (!r.solved) return r;

    og::PathGeometric path(*pdef->getSolutionPath()->as<og::PathGeometric>());
    r.raw_path_length = path.length();
    if (options.simplify) {
        og::PathSimplifier simplifier(full_si);
        const std::uint64_t c0 = checker.checks();
        const auto s0 = std::chrono::steady_clock::now();
        simplifier.shortcutPath(path);
        r.simplify_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - s0).count();
        r.simplify_checks = checker.checks() - c0;
    }
    r.path_length = path.length();
    for (const ob::State* state : path.getStates()) {
        std::vector<double> q(full.stride);
        to_storage(full, state, q.data());
        r.path.push_back(std::move(q));
    }
    return r;
}

}  // namespace detail

// OMPL reports misuse by throwing; here that becomes an error value.
template <class Checker>
[[nodiscard]] Expected<RunResult, std::string> run_ompl(const Model& model, Checker& checker,
                                                        const RunOptions& options) {
    try {
        return detail::run(model, checker, options);
    } catch (const ompl::Exception& e) {
        return fail(std::string("OMPL: ") + e.what());
    } catch (const std::exception& e) {
        return fail(std::string("OMPL run failed: ") + e.what());
    }
}

}  // namespace qs::ompl_bridge
