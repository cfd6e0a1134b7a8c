// Distance throughput: the same random configurations of every bundled robot's full level through
// the native clearance query (engine/collision/clearance.hpp) and FCL's distance query
// (FclChecker::distance: its broad phase over the obstacles, GJK per pair, the self pairs),
// both computing the smallest distance between the robot's bodies and everything else. Prints a
// markdown table of microseconds per configuration (thread CPU time, the median of --repeat
// passes) and the ratio, and the largest disagreement between the two answers.
// A second column times what certification asks at a state (bound() with caps of 5 cm per body
// after a prepare over the whole scene): how the planner uses the query.
//
//   bench_distance [--configs N] [--robots DIR] [--repeat R]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

#include "dsl/frontend.hpp"
#include "tools/common/thread_time.hpp"
#include "engine/collision/clearance.hpp"
#include "engine/collision/fcl_checker.hpp"
#include "engine/core/rng.hpp"
#include "engine/core/space.hpp"
#include "engine/planner/fiber.hpp"

using namespace qs;

namespace {

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
    std::size_t configs = 2000, repeat = 3;
    std::string robots = "robots";
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if ((a == "--configs" || a == "--repeat" || a == "--robots") && i + 1 < argc) {
            const std::string v = argv[++i];
            if (a == "--robots") robots = v;
            else {
                char* end = nullptr;
                const unsigned long long n = std::strtoull(v.c_str(), &end, 10);
                if (!end || *end || n == 0) {
                    std::fprintf(stderr, "bench_distance: %s takes a positive integer, not '%s'\n", a.c_str(), v.c_str());
                    return 2;
                }
                (a == "--configs" ? configs : repeat) = static_cast<std::size_t>(n);
            }
        } else {
            std::fprintf(stderr, "usage: bench_distance [--configs N] [--robots DIR] [--repeat R]\n");
            return 2;
        }
    }
    std::vector<std::filesystem::path> files;
    for (const auto& e : std::filesystem::directory_iterator(robots))
        if (e.path().extension() == ".qs") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    std::printf("| robot | native nearest (us) | FCL distance (us) | FCL / native | native bound, caps 5 cm (us) | max |native - FCL| |\n");
    std::printf("|---|---:|---:|---:|---:|---:|\n");
    for (const auto& f : files) {
        auto compiled = compile_file(f.string());
        if (!compiled) {
            std::fputs(render(compiled.error()).c_str(), stderr);
            return 2;
        }
        const Model& m = *compiled;
        const std::size_t level = m.levels.size() - 1;
        const Level& l = m.full_level();
        const Metric metric = metric_for(l);
        const std::size_t stride = metric.stride();
        std::vector<double> q(configs * stride);
        Rng rng(3);
        for (std::size_t c = 0; c < configs; ++c) sample_uniform(metric, rng, q.data() + c * stride);
        NativeClearance native(m);
        FclChecker fcl(m);
        std::vector<double> ours(configs), ref(configs);
        std::vector<double> tn, tf, tb;
        const std::size_t n = l.body_end - l.body_begin, pairs = l.pair_end - l.pair_begin;
        std::vector<double> cap(n, 0.05), out(n), pcap(pairs, 0.05), pout(pairs), inf(std::max(n, pairs), INFINITY);
        for (std::size_t r = 0; r < repeat; ++r) {
            double t0 = thread_seconds();
            for (std::size_t c = 0; c < configs; ++c) ours[c] = native.nearest(level, q.data() + c * stride).distance;
            tn.push_back((thread_seconds() - t0) * 1e6 / static_cast<double>(configs));
            t0 = thread_seconds();
            for (std::size_t c = 0; c < configs; ++c) ref[c] = fcl.distance(level, q.data() + c * stride);
            tf.push_back((thread_seconds() - t0) * 1e6 / static_cast<double>(configs));
            native.prepare(level, q.data(), std::span(inf).first(n), std::span(inf).first(pairs));  // the whole scene
            t0 = thread_seconds();
            for (std::size_t c = 0; c < configs; ++c) native.bound(level, q.data() + c * stride, cap, out, pcap, pout);
            tb.push_back((thread_seconds() - t0) * 1e6 / static_cast<double>(configs));
        }
        double worst = 0;
        for (std::size_t c = 0; c < configs; ++c)
            if (std::isfinite(ref[c]) || std::isfinite(ours[c])) worst = std::max(worst, std::fabs(ours[c] - ref[c]));
        const double a = median(tn), b = median(tf);
        std::printf("| %s | %.2f | %.2f | %.1f | %.2f | %.2g |\n", f.filename().string().c_str(), a, b, b / a, median(tb),
                    worst);
    }
    return 0;
}
