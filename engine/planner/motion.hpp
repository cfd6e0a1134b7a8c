#pragma once
// Edge validation. An edge a -> b of a level is valid when the states interpolate(a, b, i / n),
// i = 1..n, are free, with n = max(1, ceil(distance(a, b) / step)) and step = resolution x the
// level's extent. `a` is known valid. The fine check of returned paths also bounds the motion in
// the world: n is at least ceil(sweep(a, b) / max_move) (engine/core/sweep.hpp), so that no point of
// any body moves more than max_move between two checked states, however far a small change of
// configuration swings a long arm. `qsplan verify` checks exactly the same states, so an edge
// accepted here at the fine resolution by the same checker verifies.
//
// States go to the checker in batches, ordered coarse to fine (b first, then the midpoint, the
// quarter points, ...: bisection order), so that a blocked edge is usually rejected after a few states.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "engine/core/checker.hpp"
#include "engine/core/space.hpp"
#include "engine/core/sweep.hpp"

namespace qs {

// How much finer than the planning resolution the final path is checked (and verified).
inline constexpr double kFineFactor = 10;
[[nodiscard]] inline double fine_resolution(double resolution) { return resolution / kFineFactor; }
[[nodiscard]] inline double edge_step(const Metric& m, double resolution) { return resolution * m.extent; }

[[nodiscard]] inline std::uint32_t edge_segments(double distance, double step) {
    const double n = std::ceil(distance / step);
    if (!(n >= 1)) return 1;  // also catches NaN
    return n > 1.0e9 ? 1000000000U : static_cast<std::uint32_t>(n);
}

// The fine check's bound on body motion between checked states, as a fraction of the world's
// diagonal: a collision deeper than half of it cannot hide between two checked states.
inline constexpr double kFineMove = 1e-4;
[[nodiscard]] inline double fine_move(const Model& model) { return kFineMove * norm(model.world_upper - model.world_lower); }

// How finely an edge is cut: by a step in the metric and, when `sweep` is set, so that no body
// point moves more than `max_move` between states. Converts from a plain step.
struct EdgeResolution {
    double step = 0;
    const SweepBound* sweep = nullptr;  // not owned; outlives the resolution
    double max_move = 0;

    EdgeResolution(double step_) : step(step_) {}  // NOLINT: a plain step is a resolution
    EdgeResolution(double step_, const SweepBound& sweep_, double max_move_)
        : step(step_), sweep(&sweep_), max_move(max_move_) {}

    [[nodiscard]] std::uint32_t segments(const Metric& m, const double* a, const double* b) const {
        const std::uint32_t n = edge_segments(distance(m, a, b), step);
        return sweep ? std::max(n, edge_segments(qs::sweep(*sweep, a, b), max_move)) : n;
    }
};

template <CollisionChecker Checker>
class MotionValidator {
public:
    static constexpr std::uint32_t kMaxBatch = 16;

    MotionValidator(const Metric& metric, std::size_t level, EdgeResolution resolution)
        : metric_(&metric), level_(level), res_(resolution), scratch_(kMaxBatch * metric.stride()) {}

    [[nodiscard]] double step() const { return res_.step; }

    // Interpolated states submitted to the checker so far.
    [[nodiscard]] std::uint64_t states() const { return states_; }

    [[nodiscard]] bool valid(Checker& checker, const double* a, const double* b) {
        const std::uint32_t n = res_.segments(*metric_, a, b);
        count_ = 0;
        batch_ = 2;  // small first batches: most blocked edges fail at b or the midpoint
        if (!push(checker, a, b, n, n)) return false;
        if (n > 1) {
            // Bisection order: the odd multiples of P/2, P/4, ..., 1 for P the power of two at
            // least n, scaled to [0, n] and rounded; every interior index is hit (steps of n/P
            // <= 1), the first time it comes up.
            std::uint64_t P = 1;
            while (P < n) P *= 2;
            seen_.assign((n + 63) / 64, 0);
            for (std::uint64_t s = P / 2; s >= 1; s /= 2)
                for (std::uint64_t j = s; j < P; j += 2 * s) {
                    const auto i = static_cast<std::uint32_t>((j * n + P / 2) / P);
                    if (i == 0 || i >= n || (seen_[i >> 6] >> (i & 63) & 1)) continue;
                    seen_[i >> 6] |= std::uint64_t{1} << (i & 63);
                    if (!push(checker, a, b, i, n)) return false;
                }
        }
        return flush(checker);
    }

    // For Extend::Partial: how many of the edge's states, in order from a, are free before the
    // first colliding one (n, which `segments` receives, when the whole edge is free). The
    // states are those valid() checks, so `== segments` is exactly valid()'s verdict.
    [[nodiscard]] std::uint32_t free_prefix(Checker& checker, const double* a, const double* b, std::uint32_t& segments) {
        const std::uint32_t n = res_.segments(*metric_, a, b);
        segments = n;
        const std::size_t stride = metric_->stride();
        std::uint32_t batch = 2;
        for (std::uint32_t i = 1; i <= n;) {
            const std::uint32_t count = std::min(batch, n - i + 1);
            for (std::uint32_t c = 0; c < count; ++c)
                interpolate(*metric_, a, b, static_cast<double>(i + c) / static_cast<double>(n), scratch_.data() + c * stride);
            states_ += count;
            const std::int64_t hit = checker.first_collision(level_, std::span<const double>(scratch_.data(), count * stride));
            if (hit >= 0) return i - 1 + static_cast<std::uint32_t>(hit);
            i += count;
            batch = std::min(kMaxBatch, batch * 2);
        }
        return n;
    }

private:
    bool push(Checker& checker, const double* a, const double* b, std::uint32_t i, std::uint32_t n) {
        const std::size_t stride = metric_->stride();
        interpolate(*metric_, a, b, static_cast<double>(i) / static_cast<double>(n), scratch_.data() + count_ * stride);
        if (++count_ < batch_) return true;
        return flush(checker);
    }

    bool flush(Checker& checker) {
        if (count_ == 0) return true;
        const std::size_t stride = metric_->stride();
        states_ += count_;
        const bool ok = checker.first_collision(level_, std::span<const double>(scratch_.data(), count_ * stride)) < 0;
        count_ = 0;
        batch_ = std::min(kMaxBatch, batch_ * 2);
        return ok;
    }

    const Metric* metric_;
    std::size_t level_;
    EdgeResolution res_;
    std::vector<double> scratch_;
    std::vector<std::uint64_t> seen_;  // interior indices already queued
    std::uint32_t count_ = 0, batch_ = 2;
    std::uint64_t states_ = 0;
};

// The first colliding state of the edge a -> b in order along the edge: its index i in 1..n
// (the state is left in `state`), or 0 when every state is free. Used by `qsplan verify` to
// report where a path fails; `segments` receives n.
template <CollisionChecker Checker>
[[nodiscard]] std::uint32_t first_colliding_state(Checker& checker, const Metric& m, std::size_t level,
                                                  const double* a, const double* b, const EdgeResolution& step,
                                                  std::uint32_t& segments, std::vector<double>& state) {
    const std::uint32_t n = step.segments(m, a, b);
    segments = n;
    state.resize(m.stride());
    for (std::uint32_t i = 1; i <= n; ++i) {
        interpolate(m, a, b, static_cast<double>(i) / static_cast<double>(n), state.data());
        if (checker.first_collision(level, std::span<const double>(state.data(), state.size())) >= 0) return i;
    }
    return 0;
}

// Where a whole path of full-space configurations (back to back, the level's stride each) fails:
// it does not start at `start` or end at `goal`, its first state collides, or a state of a segment
// at `step` collides. `qsplan verify` reports it; `qsplan bench --vs-ompl` counts an OMPL path
// with a fault as unsolved.
struct PathFault {
    enum class Kind { Empty, WrongStart, WrongGoal, FirstState, Segment } kind = Kind::Empty;
    std::size_t segment = 0;           // Segment: the segment's index
    std::uint32_t state = 0, states = 0;  // Segment: the colliding state's index in 1..states
    std::vector<double> config;        // the offending configuration
};

template <CollisionChecker Checker>
[[nodiscard]] std::optional<PathFault> check_path(Checker& checker, const Metric& m, std::size_t level,
                                                  std::span<const double> path, const double* start,
                                                  const double* goal, const EdgeResolution& step,
                                                  std::uint64_t* states_checked = nullptr) {
    const std::size_t stride = m.stride();
    const std::size_t waypoints = stride ? path.size() / stride : 0;
    PathFault f;
    if (waypoints == 0) return f;
    const double* first = path.data();
    const double* last = path.data() + (waypoints - 1) * stride;
    const auto fault = [&](PathFault::Kind k, const double* q) {
        f.kind = k;
        f.config.assign(q, q + stride);
        return f;
    };
    if (distance(m, first, start) > 1e-9) return fault(PathFault::Kind::WrongStart, first);
    if (distance(m, last, goal) > 1e-9) return fault(PathFault::Kind::WrongGoal, last);
    if (checker.first_collision(level, std::span<const double>(first, stride)) >= 0)
        return fault(PathFault::Kind::FirstState, first);
    std::uint64_t states = 1;
    std::vector<double> state;
    for (std::size_t s = 0; s + 1 < waypoints; ++s) {
        const double* a = path.data() + s * stride;
        std::uint32_t n = 0;
        const std::uint32_t bad = first_colliding_state(checker, m, level, a, a + stride, step, n, state);
        if (bad != 0) {
            f.segment = s;
            f.state = bad;
            f.states = n;
            return fault(PathFault::Kind::Segment, state.data());
        }
        states += n;
    }
    if (states_checked) *states_checked = states;
    return std::nullopt;
}

}  // namespace qs
