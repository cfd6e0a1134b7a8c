#pragma once
// Edge validation. An edge a -> b of a level is valid when the states interpolate(a, b, i / n),
// i = 1..n, are free, with n = max(1, ceil(distance(a, b) / step)) and step = resolution x the
// level's extent. `a` is known valid. `qsplan verify` checks exactly the same states at the fine
// resolution, so an edge accepted here at the fine resolution by the same checker verifies.
//
// States go to the checker in batches, ordered coarse to fine (b first, then the midpoint, the
// quarter points, ...: bisection order), so that a blocked edge is usually rejected after a few states.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "engine/space.hpp"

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

template <class Checker>
class MotionValidator {
public:
    static constexpr std::uint32_t kMaxBatch = 16;

    MotionValidator(const Metric& metric, std::size_t level, double step)
        : metric_(&metric), level_(level), step_(step), scratch_(kMaxBatch * metric.stride()) {}

    [[nodiscard]] double step() const { return step_; }

    // Interpolated states submitted to the checker so far.
    [[nodiscard]] std::uint64_t states() const { return states_; }

    [[nodiscard]] bool valid(Checker& checker, const double* a, const double* b) {
        const std::uint32_t n = edge_segments(distance(*metric_, a, b), step_);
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
    double step_;
    std::vector<double> scratch_;
    std::vector<std::uint64_t> seen_;  // interior indices already queued
    std::uint32_t count_ = 0, batch_ = 2;
    std::uint64_t states_ = 0;
};

// The first colliding state of the edge a -> b in order along the edge: its index i in 1..n
// (the state is left in `state`), or 0 when every state is free. Used by `qsplan verify` to
// report where a path fails; `segments` receives n.
template <class Checker>
[[nodiscard]] std::uint32_t first_colliding_state(Checker& checker, const Metric& m, std::size_t level,
                                                  const double* a, const double* b, double step,
                                                  std::uint32_t& segments, std::vector<double>& state) {
    const std::uint32_t n = edge_segments(distance(m, a, b), step);
    segments = n;
    state.resize(m.stride());
    for (std::uint32_t i = 1; i <= n; ++i) {
        interpolate(m, a, b, static_cast<double>(i) / static_cast<double>(n), state.data());
        if (checker.first_collision(level, std::span<const double>(state.data(), state.size())) >= 0) return i;
    }
    return 0;
}

}  // namespace qs
