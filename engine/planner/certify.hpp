#pragma once
// Certified motions: a proof that along the whole edge a -> b (the metric's interpolation:
// positions and joints linearly, SE(2)'s heading the short way, SO(3) by slerp) every body keeps
// at least a clearance D from every obstacle and from every body it may collide with, by
// conservative advancement (Schwarzer, Saha and Latombe, IEEE T-RO 2005).
//
// Proof. Let rate_i be body_sweeps' bound on how far any point of body i moves over the whole edge
// (engine/core/sweep.hpp): every coordinate moves at a constant rate in t, so over [t, t + dt]
// no point of body i moves more than dt rate_i. At a state q(t) the clearance query gives lower
// bounds l_i on body i's distance to the obstacles and l_p on each self pair's distance
// (ClearanceBounds, engine/core/checker.hpp). Over [t, t + dt] the distance of body i to a fixed
// obstacle shrinks by at most dt rate_i, and that of a pair (i, j) by at most dt (rate_i + rate_j),
// since each body's points move at most that far. So with
//   dt = share * min( min_i (l_i - K) / rate_i,  min_p (l_p - K) / (rate_i + rate_j) ),
// K = D + floor / 2, share <= 1, every clearance stays >= K on [t, t + dt]. Repeating from
// t + dt until t >= 1 covers [0, 1], both end states included. Where some l - D falls below
// `floor`, the proof stops: the edge is "colliding or too close to prove". Each step is at least
// share * floor / (2 max rate) long, so an edge takes at most 2 max rate / (share floor) + 1
// steps; a cap on steps ends the rare edge that creeps along a wall all the way.
//
// A certified edge thus keeps D + floor / 2, not just D: a second proof with a quarter of the
// floor (`qsplan verify`) can never get stuck on it, since every bound it meets is above
// D + floor / 2 less the clearance query's rounding allowance.
//
// Limits: the interpolation is linear in every bounded coordinate (joints with stops and the
// base's position; continuous joints and headings have no limits), and the bounds are intervals,
// so an edge between states within the limits stays within them everywhere.
//
// The proven clearance of a step is min_i (l_i - dt rate_i) (and likewise for pairs), at least K.
// In `tight` mode (reports) every pair is measured at every state, the end state included, and
// the step's clearance is the two-sided bound from both of its ends (note_interval); a smaller
// share makes it track the true clearance more closely at the price of more steps (`qsplan
// verify` reports with share 0.1: within about 5% of the slack above D).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "engine/core/checker.hpp"
#include "engine/core/model.hpp"
#include "engine/core/space.hpp"
#include "engine/core/sweep.hpp"

namespace qs {

// The floor below which a clearance is not proven, as a fraction of the world's diagonal.
inline constexpr double kCertifyFloor = 1e-5;

struct CertifyLimits {
    double clearance = 0;   // D, model units
    double floor = 0;       // model units
    double share = 1;       // of each proven safe step taken, in (0, 1]
    std::uint32_t max_steps = 1U << 16;
    // Measure every pair at every state (no caps) so that the proven clearance is the real one's
    // lower bound rather than just "at least D": reports; planning leaves it off.
    bool tight = false;
};

// D = `clearance`, the floor at kCertifyFloor of the world's diagonal.
[[nodiscard]] inline CertifyLimits certify_limits(const Model& model, double clearance, double share = 1) {
    CertifyLimits l;
    l.clearance = clearance;
    l.floor = kCertifyFloor * norm(model.world_upper - model.world_lower);
    l.share = share;
    return l;
}

struct EdgeCertificate {
    bool certified = false;
    double t = 0;                  // how far the proof got: 1 when certified
    std::uint32_t steps = 0;       // states measured
    double proven = INFINITY;      // the lowest proven clearance over [0, t]
    double proven_t = 0;           // the state where that step started
    std::int32_t body = -1;        // the step's nearest body (level-local), or -1
    std::int32_t pair = -1;        // or its nearest self pair (level-local), or -1
};

template <ClearanceBounds Clearance>
class EdgeCertifier {
public:
    EdgeCertifier(const Model& model, const Metric& metric, std::size_t level, CertifyLimits limits)
        : metric_(&metric), level_(level), limits_(limits), sweep_(body_sweep(model, model.levels[level])) {
        const Level& l = model.levels[level];
        pair_a_.reserve(l.pair_end - l.pair_begin);
        for (std::uint32_t p = l.pair_begin; p < l.pair_end; ++p) {
            pair_a_.push_back(model.self_pairs.a[p] - l.body_begin);
            pair_b_.push_back(model.self_pairs.b[p] - l.body_begin);
        }
        const std::size_t n = sweep_.bodies, pairs = pair_a_.size();
        rate_.resize(n);
        cap_.resize(n);
        low_.resize(n);
        pair_rate_.resize(pairs);
        pair_cap_.resize(pairs);
        pair_low_.resize(pairs);
        q_.resize(metric.stride());
    }

    [[nodiscard]] const CertifyLimits& limits() const { return limits_; }
    [[nodiscard]] std::uint64_t states() const { return states_; }  // measured so far, all edges
    [[nodiscard]] std::uint64_t edges() const { return edges_; }

    [[nodiscard]] bool certify(Clearance& clearance, const double* a, const double* b, EdgeCertificate* out = nullptr) {
        EdgeCertificate c;
        ++edges_;
        body_sweeps(sweep_, a, b, rate_.data());
        for (std::size_t p = 0; p < pair_a_.size(); ++p) pair_rate_[p] = rate_[pair_a_[p]] + rate_[pair_b_[p]];
        const double D = limits_.clearance, floor = limits_.floor, share = limits_.share;
        const double keep = D + floor / 2;  // what every step proves
        // Nothing farther at a than the largest cap plus the body's motion can matter on the edge.
        for (std::size_t i = 0; i < rate_.size(); ++i) cap_[i] = limits_.tight ? INFINITY : keep + floor + rate_[i] * (1 + 1 / share);
        for (std::size_t p = 0; p < pair_rate_.size(); ++p)
            pair_cap_[p] = limits_.tight ? INFINITY : keep + floor + pair_rate_[p] * (1 + 1 / share);
        clearance.prepare(level_, a, cap_, pair_cap_);
        double t = 0, t_prev = 0;
        bool have_prev = false;
        while (c.steps < limits_.max_steps) {
            measure(clearance, a, b, t, keep);
            ++c.steps;
            if (have_prev) note_interval(c, t_prev, t - t_prev);
            double step = INFINITY;
            if (stuck(c, t, D + floor, step)) break;
            if (!(t < 1)) {  // tight mode measured the end state: the edge is done
                c.certified = true;
                break;
            }
            const double dt = std::min(share * step, 1 - t);
            if (limits_.tight) {
                prev_low_ = low_;
                prev_pair_low_ = pair_low_;
                have_prev = true;
                t_prev = t;
                t = share * step >= 1 - t ? 1.0 : t + dt;
                continue;
            }
            // One-sided: over [t, t + dt] each clearance stays above its bound less dt x its rate.
            for (std::size_t i = 0; i < rate_.size(); ++i) note(c, low_[i] - dt * rate_[i], t, static_cast<std::int32_t>(i), -1);
            for (std::size_t p = 0; p < pair_rate_.size(); ++p)
                note(c, pair_low_[p] - dt * pair_rate_[p], t, -1, static_cast<std::int32_t>(p));
            t += share * step;  // may pass 1 (or be infinite: nothing moves)
            if (!(t < 1)) {
                c.certified = true;
                break;
            }
        }
        c.t = c.certified ? 1.0 : t;
        states_ += c.steps;
        if (out) *out = c;
        return c.certified;
    }

private:
    // The bounds at q(t) into low_ and pair_low_; caps let a body that cannot come within `keep`
    // of anything before the edge's end skip its exact distances.
    void measure(Clearance& clearance, const double* a, const double* b, double t, double keep) {
        interpolate(*metric_, a, b, t, q_.data());
        const double rest = (1 - t) / limits_.share;
        const auto cap = [&](double rate) { return limits_.tight ? INFINITY : keep + limits_.floor + rate * rest; };
        for (std::size_t i = 0; i < rate_.size(); ++i) cap_[i] = cap(rate_[i]);
        for (std::size_t p = 0; p < pair_rate_.size(); ++p) pair_cap_[p] = cap(pair_rate_[p]);
        clearance.bound(level_, q_.data(), cap_, low_, pair_cap_, pair_low_);
    }

    // Whether some clearance at the state is below `least` (the proof stops; the certificate
    // names it); else the largest safe step, in t, that keeps every clearance >= D + floor / 2.
    bool stuck(EdgeCertificate& c, double t, double least, double& step) {
        const double keep = limits_.clearance + limits_.floor / 2;
        const auto visit = [&](double low, double rate, std::int32_t body, std::int32_t pair) {
            if (!(low >= least)) {
                c.body = body;
                c.pair = pair;
                c.proven_t = t;
                c.proven = std::min(c.proven, low);
                return true;
            }
            if (rate > 0) step = std::min(step, (low - keep) / rate);
            return false;
        };
        for (std::size_t i = 0; i < rate_.size(); ++i)
            if (visit(low_[i], rate_[i], static_cast<std::int32_t>(i), -1)) return true;
        for (std::size_t p = 0; p < pair_rate_.size(); ++p)
            if (visit(pair_low_[p], pair_rate_[p], -1, static_cast<std::int32_t>(p))) return true;
        return false;
    }

    // Two-sided bound over [t0, t0 + dt] from the bounds l0 (prev_) and l1 (now) at its ends: a
    // point that moves at most M = dt x rate keeps at least max(l0 - s, l1 - (M - s)) at the
    // instant it has moved s, whose minimum over s in [0, M] is max((l0 + l1 - M) / 2, l0 - M,
    // l1 - M).
    void note_interval(EdgeCertificate& c, double t0, double dt) {
        const auto two_sided = [](double l0, double l1, double M) {
            return std::max({(l0 + l1 - M) / 2, l0 - M, l1 - M});
        };
        for (std::size_t i = 0; i < rate_.size(); ++i)
            note(c, two_sided(prev_low_[i], low_[i], dt * rate_[i]), t0, static_cast<std::int32_t>(i), -1);
        for (std::size_t p = 0; p < pair_rate_.size(); ++p)
            note(c, two_sided(prev_pair_low_[p], pair_low_[p], dt * pair_rate_[p]), t0, -1, static_cast<std::int32_t>(p));
    }

    static void note(EdgeCertificate& c, double proven, double t, std::int32_t body, std::int32_t pair) {
        if (!(proven < c.proven)) return;
        c.proven = proven;
        c.proven_t = t;
        c.body = body;
        c.pair = pair;
    }

    const Metric* metric_;
    std::size_t level_;
    CertifyLimits limits_;
    BodySweep sweep_;
    std::vector<std::uint32_t> pair_a_, pair_b_;
    std::vector<double> rate_, cap_, low_, pair_rate_, pair_cap_, pair_low_, q_;
    std::vector<double> prev_low_, prev_pair_low_;  // tight mode: the previous state's bounds
    std::uint64_t states_ = 0, edges_ = 0;
};

// The certificate of a whole path (waypoints back to back, the metric's stride each): every edge
// certified, the lowest proven clearance and where. `edge` is the first edge that fails, or the
// one holding the lowest clearance when all pass.
struct PathCertificate {
    bool certified = false;
    std::size_t edge = 0;
    EdgeCertificate at;        // that edge's certificate
    std::uint64_t steps = 0;   // states measured, all edges
};

template <ClearanceBounds Clearance>
[[nodiscard]] PathCertificate certify_path(EdgeCertifier<Clearance>& cert, Clearance& clearance, std::size_t stride,
                                           std::span<const double> path) {
    PathCertificate pc;
    pc.certified = true;
    for (std::size_t k = stride, e = 0; k < path.size(); k += stride, ++e) {
        EdgeCertificate c;
        const bool ok = cert.certify(clearance, path.data() + k - stride, path.data() + k, &c);
        pc.steps += c.steps;
        if (!ok) {
            pc.certified = false;
            pc.edge = e;
            pc.at = c;
            return pc;
        }
        if (e == 0 || c.proven < pc.at.proven) {
            pc.edge = e;
            pc.at = c;
        }
    }
    return pc;
}

}  // namespace qs
