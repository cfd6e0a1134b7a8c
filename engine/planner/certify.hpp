#pragma once
// Certified motions: a proof that along the whole edge a -> b (the metric's interpolation:
// positions and joints linearly, SE(2)'s heading the short way, SO(3) by slerp) every body keeps
// at least a clearance D from every obstacle and from every body it may collide with, by
// conservative advancement (Schwarzer, Saha and Latombe, IEEE T-RO 2005) in its two-sided form.
//
// Proof. Let rate_i be body_sweeps' bound on how far any point of body i moves over the whole edge
// (engine/core/sweep.hpp): every coordinate moves at a constant rate in t, so over [t0, t1] no
// point of body i moves more than M_i = (t1 - t0) rate_i. The clearance query gives lower bounds
// l_i on body i's distance to the obstacles at a state and l_p on each self pair's distance
// (ClearanceBounds, engine/core/checker.hpp); a pair (i, j) moves apart or together by at most
// M_i + M_j. Between two states t0 and t1 where body i has bounds l0 and l1, at the instant its
// points have moved s from t0 they have at most M - s left to go to t1, so its clearance is at
// least max(l0 - s, l1 - (M - s)); the smallest over s in [0, M] is
//   max((l0 + l1 - M) / 2, l0 - M, l1 - M)          (two_sided below).
// An interval is accepted when that is at least K = D + floor / 2 for every body and pair;
// otherwise it is split at its midpoint, which is measured. Both ends of the edge are measured
// first, so a blocked end is found at once. Where a measured bound falls below D + floor the
// proof stops: the edge is "colliding or too close to prove". Every split measures a state whose
// bounds are >= D + floor, so an interval of motion M <= floor is always accepted; an edge thus
// takes at most about 2 max rate / floor states, and a cap on states ends the rare edge that
// creeps along a wall all the way.
//
// A certified edge thus keeps D + floor / 2, not just D: a second proof with a quarter of the
// floor (`qsplan verify`) can never get stuck on it, since every bound it meets is above
// D + floor / 2 less the clearance query's rounding allowance.
//
// Limits: the interpolation is linear in every bounded coordinate (joints with stops and the
// base's position; continuous joints and headings have no limits), and the bounds are intervals,
// so an edge between states within the limits stays within them everywhere.
//
// The proven clearance of an edge is the smallest two-sided bound of its accepted intervals. In
// `tight` mode (reports) every pair is measured at every state without caps, and an interval is
// also split until each body's motion over it is at most `share` of its slack l - D at the
// nearer end, so that the proven clearance tracks the true one (`qsplan verify`: share 0.1).
// Caps otherwise: a body whose bound is at least K + rate_i passes every interval it is in, so
// the query need not measure past that.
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
    double share = 1;       // tight mode: each interval's motion at most this share of the slack, in (0, 1]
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

// A second proof of certified edges, for reports (`qsplan verify`, the planner's certificate,
// the tests' and the bench's re-checks): tight, with a quarter of the planning floor, so that it
// cannot stop on an edge the planner certified (see the header's proof).
[[nodiscard]] inline CertifyLimits report_limits(const Model& model, double clearance, double share) {
    CertifyLimits l = certify_limits(model, clearance, share);
    l.floor /= 4;
    l.tight = true;
    return l;
}

struct EdgeCertificate {
    bool certified = false;
    double t = 0;                  // how far the proof got: 1 when certified
    std::uint32_t steps = 0;       // states measured
    double proven = INFINITY;      // the lowest proven clearance over [0, t]
    double proven_t = 0;           // where the interval holding it starts (or the proof stopped)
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
        reach_.resize(n);
        pair_reach_.resize(pairs);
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
        const std::size_t n = rate_.size(), pairs = pair_rate_.size(), width = n + pairs;
        const double keep = limits_.clearance + limits_.floor / 2;
        // Caps: past keep + rate a body passes every interval; prepare's reach adds the motion.
        for (std::size_t i = 0; i < n; ++i) cap_[i] = limits_.tight ? INFINITY : keep + rate_[i] + limits_.floor;
        for (std::size_t p = 0; p < pairs; ++p) pair_cap_[p] = limits_.tight ? INFINITY : keep + pair_rate_[p] + limits_.floor;
        for (std::size_t i = 0; i < n; ++i) reach_[i] = cap_[i] + rate_[i];
        for (std::size_t p = 0; p < pairs; ++p) pair_reach_[p] = pair_cap_[p] + pair_rate_[p];
        clearance.prepare(level_, a, reach_, pair_reach_);
        // The bounds of each measured state, `width` values each (bodies, then pairs), in a pool
        // addressed by slot; the stack holds intervals (t0, t1, slot0, slot1), left half on top.
        pool_.clear();
        stack_.clear();
        const auto measured = [&](double t) -> std::int64_t {
            measure(clearance, a, b, t);
            ++c.steps;
            const std::size_t slot = pool_.size() / std::max<std::size_t>(width, 1);
            pool_.insert(pool_.end(), low_.begin(), low_.end());
            pool_.insert(pool_.end(), pair_low_.begin(), pair_low_.end());
            return stuck(c, t) ? -1 : static_cast<std::int64_t>(slot);
        };
        const std::int64_t s0 = measured(0.0);
        const std::int64_t s1 = s0 < 0 ? -1 : measured(1.0);
        if (s0 >= 0 && s1 >= 0) {
            stack_.push_back({0.0, 1.0, static_cast<std::size_t>(s0), static_cast<std::size_t>(s1)});
            c.certified = true;
        }
        while (c.certified && !stack_.empty()) {
            const Interval iv = stack_.back();
            stack_.pop_back();
            if (accept(c, iv, width)) continue;
            const double tm = 0.5 * (iv.t0 + iv.t1);
            if (c.steps >= limits_.max_steps || !(tm > iv.t0 && tm < iv.t1)) {
                c.certified = false;
                c.t = iv.t0;
                break;
            }
            const std::int64_t sm = measured(tm);
            if (sm < 0) {
                c.certified = false;
                break;
            }
            stack_.push_back({tm, iv.t1, static_cast<std::size_t>(sm), iv.s1});
            stack_.push_back({iv.t0, tm, iv.s0, static_cast<std::size_t>(sm)});
        }
        if (c.certified) c.t = 1;
        states_ += c.steps;
        if (out) *out = c;
        return c.certified;
    }

private:
    struct Interval {
        double t0, t1;
        std::size_t s0, s1;  // pool slots of the bounds at t0 and t1
    };

    // The bounds at q(t) into low_ and pair_low_.
    void measure(Clearance& clearance, const double* a, const double* b, double t) {
        interpolate(*metric_, a, b, t, q_.data());
        clearance.bound(level_, q_.data(), cap_, low_, pair_cap_, pair_low_);
    }

    // Whether some bound at the state just measured is below D + floor: the proof stops there,
    // and the certificate names the body or pair.
    bool stuck(EdgeCertificate& c, double t) {
        const double least = limits_.clearance + limits_.floor;
        const auto hit = [&](double low, std::int32_t body, std::int32_t pair) {
            if (low >= least) return false;
            c.body = body;
            c.pair = pair;
            c.t = t;
            c.proven_t = t;
            c.proven = low;
            return true;
        };
        for (std::size_t i = 0; i < low_.size(); ++i)
            if (hit(low_[i], static_cast<std::int32_t>(i), -1)) return true;
        for (std::size_t p = 0; p < pair_low_.size(); ++p)
            if (hit(pair_low_[p], -1, static_cast<std::int32_t>(p))) return true;
        return false;
    }

    static double two_sided(double l0, double l1, double M) { return std::max({(l0 + l1 - M) / 2, l0 - M, l1 - M}); }

    // Whether every body and pair keeps K over the interval (and, in tight mode, moves at most
    // `share` of its slack); if so its proven clearance is noted.
    bool accept(EdgeCertificate& c, const Interval& iv, std::size_t width) {
        const double dt = iv.t1 - iv.t0;
        const double keep = limits_.clearance + limits_.floor / 2;
        const double* l0 = pool_.data() + iv.s0 * width;
        const double* l1 = pool_.data() + iv.s1 * width;
        double worst = INFINITY;
        std::int32_t body = -1, pair = -1;
        for (std::size_t k = 0; k < width; ++k) {
            const bool is_body = k < rate_.size();
            const double rate = is_body ? rate_[k] : pair_rate_[k - rate_.size()];
            const double M = dt * rate;
            const double v = two_sided(l0[k], l1[k], M);
            if (!(v >= keep)) return false;
            if (limits_.tight && M > limits_.share * (std::min(l0[k], l1[k]) - limits_.clearance)) return false;
            if (v < worst) {
                worst = v;
                body = is_body ? static_cast<std::int32_t>(k) : -1;
                pair = is_body ? -1 : static_cast<std::int32_t>(k - rate_.size());
            }
        }
        if (worst < c.proven) {
            c.proven = worst;
            c.proven_t = iv.t0;
            c.body = body;
            c.pair = pair;
        }
        return true;
    }

    const Metric* metric_;
    std::size_t level_;
    CertifyLimits limits_;
    BodySweep sweep_;
    std::vector<std::uint32_t> pair_a_, pair_b_;
    std::vector<double> rate_, cap_, low_, pair_rate_, pair_cap_, pair_low_, q_, reach_, pair_reach_;
    std::vector<double> pool_;       // the bounds of the edge's measured states
    std::vector<Interval> stack_;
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
