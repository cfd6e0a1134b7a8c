#pragma once
// Paths: waypoints of one level back to back (the level's stride each). Extraction from a tree,
// metric length, and shortcutting.
#include <atomic>
#include <concepts>
#include <cstdint>
#include <span>
#include <vector>

#include "engine/planner/motion.hpp"
#include "engine/core/rng.hpp"
#include "engine/core/space.hpp"
#include "engine/planner/tree.hpp"

namespace qs {

// Root .. node, in that order, into `out` (replaced).
void extract_path(const Tree& tree, std::uint32_t node, std::vector<double>& out);

[[nodiscard]] double path_length(const Metric& m, std::span<const double> path);

[[nodiscard]] inline std::size_t waypoints(const Metric& m, std::span<const double> path) {
    return path.size() / m.stride();
}

struct ShortcutSettings {
    std::uint32_t attempts = 200;        // at most this many random shortcuts
    std::uint32_t patience = 60;         // stop after this many attempts in a row without a gain
    double min_gain = 1e-9;              // relative length gain that counts as an improvement
};

struct ShortcutStats {
    std::uint32_t attempts = 0, accepted = 0;
};

// Random shortcuts between two points along the path, picked uniformly by arc length. A
// shortcut p -> q replaces the stretch between them; it is kept when it is shorter and the three
// new edges (v_i -> p, p -> q, q -> v_j+1) are valid under `motion`, so every edge of the result
// has been validated by `motion` (a MotionValidator, or anything whose valid(checker, a, b) says
// whether an edge is good: the certified planner's validator). Deterministic given `rng`.
template <class Motion, class Checker>
concept EdgeValidator = requires(Motion& motion, Checker& checker, const double* a, const double* b) {
    { motion.valid(checker, a, b) } -> std::same_as<bool>;
};

template <class Motion, CollisionChecker Checker>
    requires EdgeValidator<Motion, Checker>
ShortcutStats shortcut(const Metric& m, Motion& motion, Checker& checker, std::vector<double>& path,
                       Rng& rng, const ShortcutSettings& settings = {}, const std::atomic<bool>* stop = nullptr);

// ---- implementation ----

namespace detail {
void arc_lengths(const Metric& m, std::span<const double> path, std::vector<double>& cum);
// Index i of the segment [cum[i], cum[i+1]) holding arc length s, and its parameter.
std::size_t locate(const std::vector<double>& cum, double s, double& t);
}  // namespace detail

template <class Motion, CollisionChecker Checker>
    requires EdgeValidator<Motion, Checker>
ShortcutStats shortcut(const Metric& m, Motion& motion, Checker& checker, std::vector<double>& path,
                       Rng& rng, const ShortcutSettings& settings, const std::atomic<bool>* stop) {
    ShortcutStats stats;
    const std::size_t stride = m.stride();
    if (path.size() < 3 * stride) return stats;  // one edge: nothing to cut
    std::vector<double> cum, next, p(stride), q(stride);
    next.reserve(path.size() + 2 * stride);
    std::uint32_t idle = 0;
    for (; stats.attempts < settings.attempts && idle < settings.patience; ++stats.attempts) {
        if (stop && stop->load(std::memory_order_relaxed)) break;
        detail::arc_lengths(m, path, cum);
        const double total = cum.back();
        double s1 = rng.uniform(0, total), s2 = rng.uniform(0, total);
        if (s1 > s2) std::swap(s1, s2);
        double t1 = 0, t2 = 0;
        const std::size_t i = detail::locate(cum, s1, t1), j = detail::locate(cum, s2, t2);
        ++idle;
        if (i == j) continue;  // both on one edge: a straight edge cannot get shorter
        const double* vi = path.data() + i * stride;
        const double* vi1 = vi + stride;
        const double* vj = path.data() + j * stride;
        const double* vj1 = vj + stride;
        interpolate(m, vi, vi1, t1, p.data());
        interpolate(m, vj, vj1, t2, q.data());
        // Points that coincide with a waypoint are not inserted twice.
        const bool keep_p = distance(m, vi, p.data()) > 1e-12;
        const bool keep_q = distance(m, q.data(), vj1) > 1e-12;
        const double* from = keep_p ? p.data() : vi;
        const double* to = keep_q ? q.data() : vj1;
        const double before = cum[j + 1] - cum[i];
        const double after = distance(m, vi, from) + distance(m, from, to) + distance(m, to, vj1);
        if (!(after < before * (1 - settings.min_gain))) continue;
        // The new edge first: it is the one likely to be blocked, while the two pieces of the
        // path's own edges are nearly always free and so cost all of their states.
        if (!motion.valid(checker, from, to)) continue;
        if (keep_p && !motion.valid(checker, vi, from)) continue;
        if (keep_q && !motion.valid(checker, to, vj1)) continue;
        next.assign(path.begin(), path.begin() + static_cast<std::ptrdiff_t>((i + 1) * stride));
        if (keep_p) next.insert(next.end(), p.begin(), p.end());
        if (keep_q) next.insert(next.end(), q.begin(), q.end());
        next.insert(next.end(), path.begin() + static_cast<std::ptrdiff_t>((j + 1) * stride), path.end());
        path.swap(next);
        ++stats.accepted;
        idle = 0;
    }
    return stats;
}

}  // namespace qs
