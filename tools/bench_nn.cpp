// Nearest-neighbour benchmark: query time of qs::NearestIndex against tree size for the level
// kinds of the benchmark suite, with brute force for scale. Prints a markdown table.
//   bench_nn [--max N] [--sizes N,N,...] [--queries Q] [--workload uniform|rrt|both] [--space NAME]
// Sizes default to 10^3, 10^4, ... up to --max; --sizes lists them instead (small trees, where a
// planner on the planar arms spends its time, are 100 to 1000 nodes).
// Workloads:
//   uniform: points and queries uniform in the level's bounds.
//   rrt: the points are an RRT grown in half of the space (first coordinate below its midpoint:
//     samples uniform in that half, the nearest node steered towards them by at most 5% of the
//     space's extent), the queries uniform over the whole space, as a planner's samples are while
//     its tree covers one side of a wall. The tree of N nodes is the first N nodes of one growth.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

#include "engine/nearest/nearest.hpp"
#include "engine/core/rng.hpp"
#include "engine/core/space.hpp"
#include "tools/common/cli_args.hpp"

namespace {

using qs::kPi;
using Clock = std::chrono::steady_clock;

struct Space {
    const char* name;
    qs::Metric metric;
};

qs::Metric make_metric(qs::BaseMode base, std::size_t joints) {
    qs::Level l;
    l.base = base;
    if (base == qs::BaseMode::SE2) {
        l.lower = {-5, -5, -kPi};
        l.upper = {5, 5, kPi};
    } else if (base == qs::BaseMode::SE3) {
        l.lower = {-5, -5, -5, -1, -1, -1, -1};
        l.upper = {5, 5, 5, 1, 1, 1, 1};
    }
    l.joint_dofs = static_cast<std::uint16_t>(joints);
    for (std::size_t j = 0; j < joints; ++j) {
        l.lower.push_back(-3);  // revolute limits: linear joint coordinates
        l.upper.push_back(3);
    }
    l.stride = static_cast<std::uint16_t>(l.lower.size());
    return qs::metric_for(l);
}

// Uniform in the bounds; `half` keeps the first coordinate below its midpoint.
void sample(const qs::Metric& m, qs::Rng& rng, double* out, bool half = false) {
    for (std::size_t k = 0; k < m.stride();) {
        if (m.kind[k] == qs::CoordKind::Quat) {
            const qs::Quat q = rng.quaternion();
            out[k] = q.x; out[k + 1] = q.y; out[k + 2] = q.z; out[k + 3] = q.w;
            k += 4;
        } else {
            const double hi = half && k == 0 ? 0.5 * (m.lower[k] + m.upper[k]) : m.upper[k];
            out[k] = rng.uniform(m.lower[k], hi);
            ++k;
        }
    }
}

// This thread's CPU time: on a shared machine it leaves out the time other processes run.
double cpu_ns() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) * 1e9 + static_cast<double>(ts.tv_nsec);
}

struct Totals {
    std::uint64_t checksum = 0;
    std::size_t mismatches = 0;
};

// Times `queries` uniform queries against the index over the first `count` points; prints a row.
void measure(const char* space, const char* workload, const qs::Metric& m, const std::vector<double>& pts,
             std::size_t count, const qs::NearestIndex& index, double insert_ns, std::size_t queries,
             std::uint64_t seed, Totals& totals) {
    const std::size_t n = m.stride();
    qs::Rng rng(seed);
    std::vector<double> qs_buf(queries * n);
    for (std::size_t i = 0; i < queries; ++i) sample(m, rng, qs_buf.data() + i * n);
    std::vector<double> per_query(queries);
    std::vector<std::int64_t> answers(queries);
    // Wall time per query for the median, the batch's CPU time for the mean (the timer calls,
    // about 30 ns each on the machine of BENCHMARKS.md, are included in both); then the untimed
    // mean, and the speed-up over brute force from it (brute force runs untimed too).
    const double t_all = cpu_ns();
    for (std::size_t i = 0; i < queries; ++i) {
        const auto t0 = Clock::now();
        answers[i] = index.nearest(qs_buf.data() + i * n);
        per_query[i] = std::chrono::duration<double, std::nano>(Clock::now() - t0).count();
    }
    const double mean = (cpu_ns() - t_all) / static_cast<double>(queries);
    // The same queries again without the timers, which cost more than a small tree's query.
    std::uint64_t again = 0;
    const double t_untimed = cpu_ns();
    for (std::size_t i = 0; i < queries; ++i) again = again * 31 + static_cast<std::uint64_t>(index.nearest(qs_buf.data() + i * n));
    const double untimed = (cpu_ns() - t_untimed) / static_cast<double>(queries);
    std::uint64_t first = 0;
    for (auto a : answers) first = first * 31 + static_cast<std::uint64_t>(a);
    if (again != first) ++totals.mismatches;  // the index answers a query the same way every time
    for (auto a : answers) totals.checksum = totals.checksum * 31 + static_cast<std::uint64_t>(a);
    std::nth_element(per_query.begin(), per_query.begin() + static_cast<std::ptrdiff_t>(queries / 2), per_query.end());
    const double median = per_query[queries / 2];

    std::string brute = "-", ratio = "-";
    if (count <= 10000) {
        const std::size_t bq = std::min<std::size_t>(queries, 1000);
        const double t0 = cpu_ns();
        for (std::size_t i = 0; i < bq; ++i)
            if (qs::nearest_brute_force(m, pts, count, qs_buf.data() + i * n) != answers[i]) ++totals.mismatches;
        const double bmean = (cpu_ns() - t0) / static_cast<double>(bq);
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.0f", bmean);
        brute = buf;
        std::snprintf(buf, sizeof buf, "%.1fx", bmean / untimed);
        ratio = buf;
    }
    std::printf("| %s | %s | %zu | %.0f | %.0f | %.0f | %s | %s | %.0f | %.1f | %zu |\n", space, workload, count, median,
                mean, untimed, brute.c_str(), ratio.c_str(), insert_ns,
                static_cast<double>(index.memory_bytes()) / static_cast<double>(count), index.depth());
    std::fflush(stdout);
}

void run_uniform(const Space& s, const std::vector<std::size_t>& sizes, std::size_t queries, Totals& totals) {
    const qs::Metric& m = s.metric;
    const std::size_t n = m.stride();
    for (const std::size_t count : sizes) {
        qs::Rng rng(42 + count);
        std::vector<double> pts(count * n);
        for (std::size_t i = 0; i < count; ++i) sample(m, rng, pts.data() + i * n);
        qs::NearestIndex index(m, &pts);
        const double t_insert = cpu_ns();
        for (std::size_t i = 0; i < count; ++i) index.insert(static_cast<std::uint32_t>(i));
        const double insert_ns = (cpu_ns() - t_insert) / static_cast<double>(count);
        measure(s.name, "uniform", m, pts, count, index, insert_ns, queries, 7 + count, totals);
    }
}

// One RRT growth to the largest size, measured at each size (increasing). The insert column is the
// growth's CPU time per node (its nearest query, steering and insert).
void run_rrt(const Space& s, const std::vector<std::size_t>& sizes, std::size_t queries, Totals& totals) {
    const qs::Metric& m = s.metric;
    const std::size_t n = m.stride();
    const double range = 0.05 * m.extent;
    qs::Rng rng(99);
    std::vector<double> pts;
    pts.reserve(sizes.back() * n);
    pts.resize(n);
    sample(m, rng, pts.data(), true);
    qs::NearestIndex index(m, &pts);
    index.insert(0);
    std::vector<double> x(n), y(n);
    double t0 = cpu_ns();
    for (const std::size_t count : sizes) {
        while (index.size() < count) {
            sample(m, rng, x.data(), true);
            const std::int64_t near = index.nearest(x.data());
            const double* qn = pts.data() + static_cast<std::size_t>(near) * n;
            const double d = qs::distance(m, qn, x.data());
            if (!(d > 0)) continue;
            if (d > range) qs::interpolate(m, qn, x.data(), range / d, y.data());
            else y = x;
            pts.insert(pts.end(), y.begin(), y.end());
            index.insert(static_cast<std::uint32_t>(index.size()));
        }
        const double grow_ns = (cpu_ns() - t0) / static_cast<double>(count);
        measure(s.name, "rrt", m, pts, count, index, grow_ns, queries, 7 + count, totals);
        t0 = cpu_ns() - grow_ns * static_cast<double>(count);  // the next row's per-node figure spans the whole growth
    }
}

}  // namespace

constexpr const char* kUsage =
    "usage: bench_nn [--max N] [--sizes N,N,...] [--queries Q] [--workload uniform|rrt|both] [--space NAME]\n";

int main(int argc, char** argv) {
    std::size_t max_n = 1000000, queries = 10000;
    std::string workload = "both", only;
    std::vector<std::size_t> sizes;
    const std::vector<std::string_view> args = qs::cmdline::arguments(argc, argv);
    qs::cmdline::Reader in(args);
    const auto bad = [](const std::string& why) { return qs::cmdline::usage_error("bench_nn", why, kUsage); };
    while (!in.done()) {
        const std::string_view a = in.next();
        const auto v = in.value();
        if (!v) return bad(std::string(a) + " needs a value");
        const auto count = [&](std::string_view text) { return qs::cmdline::parse_number<std::size_t>(text); };
        if (a == "--max" || a == "--queries") {
            const auto c = count(*v);
            if (!c) return bad(std::string(a) + " takes a whole number, not '" + std::string(*v) + "'");
            (a == "--max" ? max_n : queries) = *c;
        } else if (a == "--workload") {
            workload = *v;
        } else if (a == "--space") {
            only = *v;
        } else if (a == "--sizes") {
            for (std::string_view rest = *v; !rest.empty();) {
                const std::size_t comma = std::min(rest.find(','), rest.size());
                const auto c = count(rest.substr(0, comma));
                if (!c || *c == 0) return bad("--sizes wants increasing positive integers, e.g. 100,300,1000");
                sizes.push_back(*c);
                rest = rest.substr(std::min(comma + 1, rest.size()));
            }
        } else {
            return bad("unknown option '" + std::string(a) + "'");
        }
    }
    if (sizes.empty())
        for (std::size_t count = 1000; count <= max_n; count *= 10) sizes.push_back(count);
    if (sizes.empty() || !std::is_sorted(sizes.begin(), sizes.end())) {
        std::fprintf(stderr, "bench_nn: no sizes, or sizes not increasing\n");
        return 2;
    }
    const std::vector<Space> spaces = {
        {"R^8", make_metric(qs::BaseMode::None, 8)},
        {"R^5", make_metric(qs::BaseMode::None, 5)},  // the 5-link arm
        {"SE(2) x R^4", make_metric(qs::BaseMode::SE2, 4)},
        {"SE(3) x R^4", make_metric(qs::BaseMode::SE3, 4)},
        {"SE(2) x R^1", make_metric(qs::BaseMode::SE2, 1)},  // the narrow_passage level
    };

    std::printf("| space | workload | nodes | query median (ns, wall) | query mean (ns, CPU) | untimed query mean (ns, CPU) | "
                "brute force mean (ns, CPU) | speed-up | insert mean (ns) | index bytes/node | depth |\n");
    std::printf("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    Totals totals;
    for (const Space& s : spaces) {
        if (!only.empty() && only != s.name) continue;
        if (workload != "rrt") run_uniform(s, sizes, queries, totals);
        if (workload != "uniform") run_rrt(s, sizes, queries, totals);
    }
    std::printf("\n(checksum %llu, brute-force mismatches %zu)\n", static_cast<unsigned long long>(totals.checksum),
                totals.mismatches);
    return totals.mismatches == 0 ? 0 : 1;
}
