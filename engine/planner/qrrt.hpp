#pragma once
// QRRT (Orthey & Toussaint, ISRR 2019, Algorithms 3-5): one RRT per level of a sequence of
// quotient spaces, smallest first, the full robot last. Level k joins the queue once level k-1
// has a path; the lower levels keep growing afterwards. Each iteration grows the level with the
// fewest nodes (priority 1/(N+1)). Level 1 samples its space uniformly; level k samples a base
// point of tree k-1 composed with a uniform sample of the fiber X_k / X_{k-1}. K = 1 is RRT.
// The base point (Settings::fiber_base, engine/planner/fiber_base.hpp): a random vertex, as the paper's
// text and OMPL 1.5.2's QRRT (QRRTImpl::sampleQuotient) do, or a uniform point on a random edge,
// as OMPL's QuotientSpaceGraph::sampleQuotient does where a planner does not override it.
//
// Connection: as in the paper's OMPL implementation (QRRTImpl::grow with a GoalState), a level
// is connected when a node added by Connect equals its goal, which happens through the
// goal-biased sample when the goal lies within `range` of the tree. No extra "try the goal from
// every new node" step: that would make the comparison with OMPL's QRRT unfair. A blocked step
// keeps nothing (Settings::extend Whole, as the paper and OMPL) unless Extend::Partial is asked
// for: then it keeps its free part up to the first colliding state.
//
// Path safety, Motion::Certified (the default): a returned path's every edge is certified
// (engine/planner/certify.hpp: proven to keep Settings::clearance from every obstacle and every
// non-adjacent body along its whole length). Without a clearance, tree edges are checked at the
// resolution, as at Motion::Resolution, and when the full level connects each edge of its tree
// path is certified in turn; an edge that fails kills its child's subtree and planning goes on
// (lazily, as the fine re-check below does). With a clearance every tree edge is certified as it
// is added, after its states pass, so that the trees themselves keep the clearance (a state check
// knows nothing of it). Shortcuts are certified the same way, so the shortened path needs no
// re-check; its tight certificate (the clearance it proves, and where) is reported.
//
// Path safety, Motion::Resolution: `qsplan verify --sampled` re-checks a path at resolution / 10 with FCL, at states between
// which no body point moves more than fine_move (engine/planner/motion.hpp). When the full level
// connects, each edge of its tree path is re-validated at those states by the fine checker;
// an edge that fails kills its child's subtree (lazily: flags plus erasure from the nearest
// index) and planning goes on. Shortcuts are tried at the metric's fine states by the planning
// checker and the shortened path is checked by the fine checker at the returned path's states;
// if that fails, shortcutting runs again under the returned path's rule, and if even that path
// fails, the tree path is returned (simplify). Every returned edge has thus passed the fine
// checker at the states `qsplan verify` checks.
//
// The planner is a template over its checkers, each a CollisionChecker (engine/core/checker.hpp):
// no virtual call per query.
#include <algorithm>
#include <atomic>
#include <cassert>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/planner/certify.hpp"
#include "engine/planner/fiber.hpp"
#include "engine/planner/fiber_base.hpp"
#include "engine/core/checker.hpp"
#include "engine/core/expected.hpp"
#include "engine/core/model.hpp"
#include "engine/planner/motion.hpp"
#include "engine/nearest/nearest.hpp"
#include "engine/planner/path.hpp"
#include "engine/core/rng.hpp"
#include "engine/core/space.hpp"
#include "engine/planner/tree.hpp"

namespace qs {

enum class StopReason : std::uint8_t { Solved, TimeLimit, IterationLimit, Interrupted };
[[nodiscard]] const char* to_string(StopReason reason);

struct LevelReport {
    std::string name;
    std::uint16_t level = 0;      // index into Model::levels
    std::uint16_t dimension = 0;
    std::uint64_t nodes = 0;      // live nodes of its tree
    bool connected = false;
};

struct PlanResult {
    bool solved = false;
    StopReason stop = StopReason::TimeLimit;
    double time_s = 0;            // whole run, shortcutting included
    double simplify_time_s = 0;
    // Within time_s, not shortcutting: re-checking connected full-level paths at the fine
    // resolution with the fine checker (FCL's verdicts: engine/collision/certified_checker.hpp in qsplan).
    // A fixed cost of every solved run, which dominated short ones while FCL alone paid it, so
    // benchmarks report it apart.
    double recheck_time_s = 0;
    std::uint64_t iterations = 0;  // GrowQRRT calls
    std::vector<LevelReport> levels;
    std::uint64_t collision_checks = 0;  // configurations checked, all checkers
    std::uint64_t simplify_checks = 0;   // of which while shortcutting
    std::uint16_t stride = 0;            // of the full level
    std::vector<double> path;            // full-level storage coordinates, back to back
    double path_length_raw = 0, path_length = 0;
    std::uint32_t rejected_paths = 0;    // tree paths that failed the fine re-check
    std::uint64_t killed_nodes = 0;      // nodes invalidated by those rejections
    bool shortcut_rejected = false;      // the fine check refused the first shortcut path (see simplify)
    std::uint32_t shortcuts = 0;         // shortcuts accepted
    double bytes_per_node = 0;           // tree + nearest index, averaged over all nodes
    // How edges were validated; for Motion::Certified the returned path's certificate: the
    // clearance it proves (at least the required one), where (edge and t) and between which
    // bodies the proof is tightest (engine/planner/certify.hpp, tight mode).
    Motion motion = Motion::Resolution;
    double certificate_time_s = 0;       // within time_s: measuring that certificate (a report)
    double required_clearance = 0;
    double proven_clearance = 0;
    std::size_t proven_edge = 0;
    double proven_t = 0;
    std::int32_t proven_body = -1, proven_pair = -1;  // level-local, as EdgeCertificate
    std::uint64_t certified_edges = 0;   // edges certified while planning, all levels
    std::uint64_t certify_states = 0;    // clearance queries they took

    [[nodiscard]] std::size_t waypoints() const { return stride ? path.size() / stride : 0; }
};

// Succeeds when `sequence` is usable: known levels, each a strict quotient of the next, ending
// with the full robot; otherwise the error says what is wrong.
[[nodiscard]] Expected<void, std::string> check_sequence(const Model& model, const Sequence& sequence);

// A stand-in for planners given no clearance query: they validate edges at the resolution.
struct NoClearance {
    void prepare(std::size_t, const double*, std::span<const double>, std::span<const double>) {}
    void bound(std::size_t, const double*, std::span<const double>, std::span<double>, std::span<const double>,
               std::span<double>) {}
};

// Plans from model.problem.start to model.problem.goal through `sequence` (check_sequence must
// accept it). `stop`, when given, ends the run as Interrupted within one iteration of being set.
// With a clearance query, Settings::motion chooses how edges are validated (the header's "Path
// safety"): Certified returns only certified paths (engine/planner/certify.hpp), proven free with
// Settings::clearance along every edge; Resolution checks states only, as OMPL does. Without one,
// edges are checked at the resolution whatever Settings::motion says (the tests' custom checkers).
// `solved`, when given, is set as soon as the full level has its path, before shortcutting, so
// that a portfolio can stop the other runs at once (engine/planner/portfolio.hpp).
template <CollisionChecker Checker, CollisionChecker FineChecker, ClearanceBounds Clearance>
[[nodiscard]] PlanResult plan_qrrt(const Model& model, const Sequence& sequence, const Settings& settings,
                                   Checker& checker, FineChecker& fine, Clearance& clearance,
                                   const std::atomic<bool>* stop = nullptr, std::atomic<bool>* solved = nullptr);

template <CollisionChecker Checker, CollisionChecker FineChecker>
[[nodiscard]] PlanResult plan_qrrt(const Model& model, const Sequence& sequence, const Settings& settings,
                                   Checker& checker, FineChecker& fine, const std::atomic<bool>* stop = nullptr,
                                   std::atomic<bool>* solved = nullptr) {
    Settings s = settings;
    s.motion = Motion::Resolution;
    NoClearance none;
    return plan_qrrt(model, sequence, s, checker, fine, none, stop, solved);
}

template <CollisionChecker Checker>
[[nodiscard]] PlanResult plan_qrrt(const Model& model, const Sequence& sequence, const Settings& settings,
                                   Checker& checker, const std::atomic<bool>* stop = nullptr) {
    return plan_qrrt(model, sequence, settings, checker, checker, stop);
}

// plan_qrrt (with a clearance query), then on_tree(level, view) once per level of the sequence,
// smallest first: `level` its index in Model::levels, `view` its final tree (Tree::view; valid
// during the call only; empty for a level the run never reached). Reading the trees changes
// nothing: the plan is plan_qrrt's.
template <CollisionChecker Checker, CollisionChecker FineChecker, ClearanceBounds Clearance, class OnTree>
[[nodiscard]] PlanResult plan_qrrt_trees(const Model& model, const Sequence& sequence, const Settings& settings,
                                         Checker& checker, FineChecker& fine, Clearance& clearance,
                                         const std::atomic<bool>* stop, OnTree&& on_tree);

// ---- implementation ----

namespace detail {

// What a level needs before planning: its metric, start and goal, Connect's range and steps,
// and the fine check's resolution (a step in the metric and a bound on body motion).
struct LevelSetup {
    std::uint16_t level = 0;
    Metric metric;
    std::vector<double> start, goal;
    double range = 0, step = 0, fine_step = 0;
    SweepBound sweep;
    double fine_move = 0;

    [[nodiscard]] EdgeResolution fine() const { return {fine_step, sweep, fine_move}; }
};

[[nodiscard]] std::vector<LevelSetup> setup_levels(const Model& model, const Sequence& sequence,
                                                   const Settings& settings);

// The queue of Algorithm 3: among the active levels, the one with the fewest nodes; ties go to
// the higher level (the one nearest the full space).
[[nodiscard]] std::size_t least_nodes(const std::uint64_t* nodes, std::size_t active);

inline constexpr double kGoalTolerance = 1e-9;

template <class Checker, class Clearance>
struct LevelState {
    LevelState(LevelSetup s, std::size_t reserve)
        : setup(std::move(s)),
          tree(static_cast<std::uint16_t>(setup.metric.stride()), reserve),
          index(setup.metric, &tree.configs()),
          motion(setup.metric, setup.level, setup.step) {
        index.reserve(reserve);
    }
    LevelState(const LevelState&) = delete;
    LevelState& operator=(const LevelState&) = delete;

    LevelSetup setup;
    Tree tree;
    NearestIndex index;
    MotionValidator<Checker> motion;
    std::unique_ptr<EdgeCertifier<Clearance>> cert;  // Motion::Certified
    std::int64_t goal_node = -1;

    [[nodiscard]] bool connected() const { return goal_node >= 0; }
};

// The certified planner's edge test: the states at the planning resolution first (a blocked edge
// is refused after a few cheap checks), then the proof.
template <class Checker, class Clearance>
struct CertifiedMotion {
    MotionValidator<Checker>& states;
    EdgeCertifier<Clearance>& cert;
    Clearance& clearance;
    [[nodiscard]] bool valid(Checker& checker, const double* a, const double* b) {
        return states.valid(checker, a, b) && cert.certify(clearance, a, b);
    }
};

template <class Checker, class FineChecker, class Clearance>
class Qrrt {
public:
    using Level_ = LevelState<Checker, Clearance>;

    Qrrt(const Model& model, const Sequence& sequence, const Settings& settings, Checker& checker,
         FineChecker& fine, Clearance& clearance, const std::atomic<bool>* stop, std::atomic<bool>* solved = nullptr)
        : model_(model), settings_(settings), checker_(checker), fine_(fine), clearance_(clearance), stop_(stop),
          solved_(solved), rng_(settings.seed), certified_(settings.motion == Motion::Certified),
          eager_(certified_ && settings.clearance > 0) {
        // Room for a few thousand nodes per level up front; beyond that the vectors grow amortised.
        const std::size_t reserve = settings.iteration_limit > 0 ? std::min<std::uint64_t>(settings.iteration_limit + 1, 4096) : 4096;
        for (auto& s : setup_levels(model, sequence, settings))
            levels_.push_back(std::make_unique<Level_>(std::move(s), reserve));
        if (certified_)
            for (auto& L : levels_)
                L->cert = std::make_unique<EdgeCertifier<Clearance>>(model, L->setup.metric, L->setup.level,
                                                                     certify_limits(model, settings.clearance));
        nodes_.assign(levels_.size(), 0);
        sample_.resize(model.full_level().stride);
        new_.resize(model.full_level().stride);
        base_.resize(model.full_level().stride);  // a lower level's stride is at most the full one
        prefix_.resize(model.full_level().stride);
    }

    PlanResult run() {
        using clock = std::chrono::steady_clock;
        const auto t0 = clock::now();
        const auto deadline = t0 + std::chrono::duration_cast<clock::duration>(
                                       std::chrono::duration<double>(std::clamp(settings_.time_limit, 0.0, 1e8)));
        const std::uint64_t checks0 = checks_so_far();
        PlanResult r;
        const std::size_t K = levels_.size();
        StopReason stop = StopReason::Solved;
        bool done = false;
        for (std::size_t k = 0; k < K && !done; ++k) {
            activate(k);
            if (k + 1 == K && levels_[k]->connected() && !accept_full_path(r)) levels_[k]->goal_node = -1;
            while (!levels_[k]->connected()) {
                if (stop_ && stop_->load(std::memory_order_relaxed)) { stop = StopReason::Interrupted; done = true; break; }
                if (settings_.iteration_limit > 0 && iterations_ >= settings_.iteration_limit) {
                    stop = StopReason::IterationLimit; done = true; break;
                }
                if ((iterations_ & 7) == 0 && clock::now() >= deadline) { stop = StopReason::TimeLimit; done = true; break; }
                const std::size_t j = least_nodes(nodes_.data(), k + 1);
                grow(j);
                ++iterations_;
                if (k + 1 == K && levels_[k]->connected() && !accept_full_path(r)) levels_[k]->goal_node = -1;
            }
        }
        const std::size_t full = K - 1;
        r.solved = !done && levels_[full]->connected();
        r.stop = r.solved ? StopReason::Solved : stop;
        r.iterations = iterations_;
        r.stride = static_cast<std::uint16_t>(levels_[full]->setup.metric.stride());
        if (r.solved) {
            if (solved_) solved_->store(true);
            const Metric& m = levels_[full]->setup.metric;
            r.path = raw_path_;
            r.path_length_raw = path_length(m, r.path);
            if (settings_.simplify) {
                const auto s0 = clock::now();
                const std::uint64_t c0 = checks_so_far();
                simplify(r);
                r.simplify_time_s = std::chrono::duration<double>(clock::now() - s0).count();
                r.simplify_checks = checks_so_far() - c0;
                if (stop_ && stop_->load(std::memory_order_relaxed)) {
                    r.solved = false;
                    r.stop = StopReason::Interrupted;
                }
            }
            r.path_length = path_length(m, r.path);
            if (certified_) {
                const auto c0 = clock::now();
                report_certificate(r);
                r.certificate_time_s = std::chrono::duration<double>(clock::now() - c0).count();
            }
        }
        report_levels(r);
        r.collision_checks = checks_so_far() - checks0;
        r.time_s = std::chrono::duration<double>(clock::now() - t0).count();
        return r;
    }

    // Each level's index in Model::levels and a view of its tree, smallest level first.
    template <class OnTree>
    void for_each_tree(OnTree&& on_tree) const {
        for (const auto& L : levels_) on_tree(L->setup.level, L->tree.view());
    }

private:
    void activate(std::size_t k) {
        Level_& L = *levels_[k];
        const auto root = L.tree.add(L.setup.start.data(), kNoParent);
        L.index.insert(root);
        nodes_[k] = 1;
        if (distance(L.setup.metric, L.setup.start.data(), L.setup.goal.data()) < kGoalTolerance) L.goal_node = root;
    }

    // GrowQRRT (Algorithm 5) on level j.
    void grow(std::size_t j) {
        Level_& L = *levels_[j];
        const Metric& m = L.setup.metric;
        const std::size_t stride = m.stride();
        double* x = sample_.data();
        // As OMPL: no goal bias once the level has its path.
        if (!L.connected() && rng_.uniform01() < settings_.goal_bias) {
            std::copy(L.setup.goal.begin(), L.setup.goal.end(), x);
        } else if (j == 0) {
            sample_uniform(m, rng_, x);
        } else {
            const Level_& B = *levels_[j - 1];
            const double* base = sample_fiber_base(B.tree, B.setup.metric, settings_.fiber_base, rng_, base_.data());
            sample_fiber(model_.levels[B.setup.level], model_.levels[L.setup.level], m, base, rng_, x);
        }
        const std::int64_t near = L.index.nearest(x);
        if (near < 0) return;
        const double* qn = L.tree.config(static_cast<std::uint32_t>(near));
        const double d = distance(m, qn, x);
        if (!(d > 0)) return;  // the sample is already a node
        double* y = new_.data();
        if (d > L.setup.range)
            interpolate(m, qn, x, L.setup.range / d, y);
        else
            std::copy(x, x + stride, y);
        if (settings_.extend == Extend::Partial ? !extend_partial(L, qn, y) : !L.motion.valid(checker_, qn, y)) return;
        if (eager_ && !L.cert->certify(clearance_, qn, y)) return;
        const std::uint32_t id = L.tree.add(y, static_cast<std::uint32_t>(near));
        L.index.insert(id);
        ++nodes_[j];
        if (!L.connected() && distance(m, y, L.setup.goal.data()) < kGoalTolerance) L.goal_node = id;
    }

    // Extend::Partial: when the step qn -> y is blocked, y becomes its last free state before
    // the first colliding one; that shorter edge is then validated as every edge is, since its
    // own states (at its own subdivision) are not the ones just checked. False: nothing to keep.
    bool extend_partial(Level_& L, const double* qn, double* y) {
        const Metric& m = L.setup.metric;
        std::uint32_t n = 0;
        const std::uint32_t free = L.motion.free_prefix(checker_, qn, y, n);
        if (free == n) return true;
        if (free == 0) return false;
        interpolate(m, qn, y, static_cast<double>(free) / static_cast<double>(n), prefix_.data());
        std::copy(prefix_.begin(), prefix_.begin() + static_cast<std::ptrdiff_t>(m.stride()), y);
        return L.motion.valid(checker_, qn, y);
    }

    // The full level just connected: re-check its tree path at the fine resolution. On failure
    // the subtree below the first bad edge dies and the level is no longer connected.
    bool accept_full_path(PlanResult& r) {
        const auto t0 = std::chrono::steady_clock::now();
        const bool ok = fine_recheck(r);
        r.recheck_time_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        return ok;
    }

    bool fine_recheck(PlanResult& r) {
        Level_& L = *levels_.back();
        const auto goal = static_cast<std::uint32_t>(L.goal_node);
        extract_path(L.tree, goal, raw_path_);
        if (eager_) return true;  // every edge of the tree was certified when it was added
        if (!fine_motion_) fine_motion_ = std::make_unique<MotionValidator<FineChecker>>(L.setup.metric, L.setup.level, L.setup.fine());
        // Walk the path's nodes root first; the edge into node n is parent(n) -> n.
        path_nodes_.clear();
        for (std::uint32_t n = goal; n != kNoParent; n = L.tree.parent(n)) path_nodes_.push_back(n);
        std::reverse(path_nodes_.begin(), path_nodes_.end());
        for (std::size_t e = 1; e < path_nodes_.size(); ++e) {
            const std::uint32_t child = path_nodes_[e];
            const double* parent = L.tree.config(path_nodes_[e - 1]);
            if (certified_ ? L.cert->certify(clearance_, parent, L.tree.config(child))
                           : fine_motion_->valid(fine_, parent, L.tree.config(child)))
                continue;
            ++r.rejected_paths;
            r.killed_nodes += L.tree.kill_subtree(child, [&](std::uint32_t n) { L.index.erase(n); });
            nodes_[levels_.size() - 1] = L.tree.live();
            return false;
        }
        return true;
    }

    // Shortcuts are tried with the metric's fine states alone (a blocked shortcut is refused
    // after a few states either way, but a free one costs all of its states, and the body-motion
    // bound multiplies them on long arms); the shortened path then passes the fine checker at the
    // returned path's states (LevelSetup::fine). Should a shortcut graze an obstacle between the
    // metric's states, shortcutting runs again from the tree path, every edge under the returned
    // path's rule, and that path is checked once more; failing that, the tree path is returned.
    void simplify(PlanResult& r) {
        Level_& L = *levels_.back();
        const Metric& m = L.setup.metric;
        if (certified_) {  // every shortcut edge is certified, so the result needs no re-check
            CertifiedMotion<Checker, Clearance> motion{L.motion, *L.cert, clearance_};
            Rng rng = Rng::derived(settings_.seed, 1);
            r.shortcuts = shortcut(m, motion, checker_, r.path, rng, ShortcutSettings{}, stop_).accepted;
            return;
        }
        MotionValidator<Checker> quick(m, L.setup.level, L.setup.fine_step);
        Rng rng = Rng::derived(settings_.seed, 1);
        ShortcutStats st = shortcut(m, quick, checker_, r.path, rng, ShortcutSettings{}, stop_);
        r.shortcuts = st.accepted;
        if (st.accepted == 0 || fine_path_valid(r.path)) return;
        r.shortcut_rejected = true;
        r.path = raw_path_;
        MotionValidator<Checker> strict(m, L.setup.level, L.setup.fine());
        rng = Rng::derived(settings_.seed, 1);
        st = shortcut(m, strict, checker_, r.path, rng, ShortcutSettings{}, stop_);
        r.shortcuts = st.accepted;
        // One checker does everything: every shortcut edge already passed it at the fine states.
        if (st.accepted == 0 || same_checker() || fine_path_valid(r.path)) return;
        r.path = raw_path_;
        r.shortcuts = 0;
    }

    bool fine_path_valid(const std::vector<double>& path) {
        Level_& L = *levels_.back();
        if (!fine_motion_) fine_motion_ = std::make_unique<MotionValidator<FineChecker>>(L.setup.metric, L.setup.level, L.setup.fine());
        const std::size_t stride = L.setup.metric.stride();
        for (std::size_t k = stride; k < path.size(); k += stride)
            if (!fine_motion_->valid(fine_, path.data() + k - stride, path.data() + k)) return false;
        return true;
    }

    // Configurations checked by both checkers (one, when they are the same) since they were made.
    [[nodiscard]] std::uint64_t checks_so_far() const {
        return checker_.checks() + (same_checker() ? 0 : fine_.checks());
    }

    [[nodiscard]] bool same_checker() const {
        return static_cast<const void*>(&checker_) == static_cast<const void*>(&fine_);
    }

    // The returned path's certificate, measured tightly (certify.hpp, share 0.5: within about a
    // quarter of the slack; `qsplan verify` measures closer) with a quarter of the
    // planning floor: every edge was certified to keep D + floor / 2, so this proof cannot stop.
    void report_certificate(PlanResult& r) {
        const Level_& L = *levels_.back();
        EdgeCertifier<Clearance> cert(model_, L.setup.metric, L.setup.level, report_limits(model_, settings_.clearance, 0.5));
        const PathCertificate pc = certify_path(cert, clearance_, L.setup.metric.stride(), r.path);
        assert(pc.certified);
        r.proven_clearance = pc.at.proven;
        r.proven_edge = pc.edge;
        r.proven_t = pc.at.proven_t;
        r.proven_body = pc.at.body;
        r.proven_pair = pc.at.pair;
    }

    void report_levels(PlanResult& r) const {
        std::size_t bytes = 0, nodes = 0;
        for (const auto& L : levels_) {
            const Level& lv = model_.levels[L->setup.level];
            r.levels.push_back({lv.name, L->setup.level, lv.dimension, L->tree.live(), L->connected()});
            bytes += L->tree.memory_bytes() + L->index.memory_bytes();
            nodes += L->tree.size();
        }
        r.bytes_per_node = nodes ? static_cast<double>(bytes) / static_cast<double>(nodes) : 0.0;
        r.motion = settings_.motion;
        r.required_clearance = certified_ ? settings_.clearance : 0.0;
        for (const auto& L : levels_)
            if (L->cert) {
                r.certified_edges += L->cert->edges();
                r.certify_states += L->cert->states();
            }
    }

    const Model& model_;
    Settings settings_;
    Checker& checker_;
    FineChecker& fine_;
    Clearance& clearance_;
    const std::atomic<bool>* stop_;
    std::atomic<bool>* solved_;
    Rng rng_;
    bool certified_;
    bool eager_;  // every tree edge certified as it is added (a clearance), else the path's lazily
    std::vector<std::unique_ptr<Level_>> levels_;
    std::vector<std::uint64_t> nodes_;
    std::vector<double> sample_, new_, base_, prefix_, raw_path_;
    std::vector<std::uint32_t> path_nodes_;
    std::unique_ptr<MotionValidator<FineChecker>> fine_motion_;
    std::uint64_t iterations_ = 0;
};

}  // namespace detail

template <CollisionChecker Checker, CollisionChecker FineChecker, ClearanceBounds Clearance>
PlanResult plan_qrrt(const Model& model, const Sequence& sequence, const Settings& settings, Checker& checker,
                     FineChecker& fine, Clearance& clearance, const std::atomic<bool>* stop, std::atomic<bool>* solved) {
    detail::Qrrt<Checker, FineChecker, Clearance> q(model, sequence, settings, checker, fine, clearance, stop, solved);
    return q.run();
}

template <CollisionChecker Checker, CollisionChecker FineChecker, ClearanceBounds Clearance, class OnTree>
PlanResult plan_qrrt_trees(const Model& model, const Sequence& sequence, const Settings& settings, Checker& checker,
                           FineChecker& fine, Clearance& clearance, const std::atomic<bool>* stop, OnTree&& on_tree) {
    detail::Qrrt<Checker, FineChecker, Clearance> q(model, sequence, settings, checker, fine, clearance, stop);
    PlanResult r = q.run();
    q.for_each_tree(on_tree);
    return r;
}

}  // namespace qs
