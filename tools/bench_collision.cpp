// Collision throughput: the same batch of random configurations of each scene's full robot
// through the native checker and the FCL reference; prints a markdown table of nanoseconds per
// configuration (thread CPU time) and the ratio, over the whole batch (uniform in the level's
// bounds: what a planner's samples look like) and over its collision-free configurations alone.
// The whole batch goes through twice: as a planner's edge checks use the checker (first_collision,
// which stops at a hit; the sweep resumes after it) and as a batch of independent queries
// (collisions: a verdict for each configuration, the batched query's own form).
// Scenes: the toy robots among random obstacles (tools/scenes/toy_models.hpp,
// collision_scenes) and every robots/*.qs file as written.
//
//   bench_collision [--configs N] [--robots DIR] [--only SUBSTRING] [--native-only] [--no-free] [--repeat R]
// --native-only skips FCL (for callgrind instruction counts of the native checker alone);
// --no-free skips the passes over the collision-free configurations; --repeat R (default 3) runs
// each timed pass R times and prints the medians.
#include <algorithm>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "dsl/frontend.hpp"
#include "tools/common/thread_time.hpp"
#include "engine/collision/collision.hpp"
#include "engine/collision/fcl_checker.hpp"
#include "tools/common/cli_args.hpp"
#include "tools/scenes/toy_models.hpp"

using namespace qs;

namespace {

// Runs the whole batch through `checker`, resuming after each hit; returns {ns per config, hits}.
// `hit_at`, when given, receives the index of every colliding configuration.
template <class Checker>
std::pair<double, std::size_t> sweep(Checker& checker, std::size_t level, std::size_t stride,
                                     const std::vector<double>& configs, std::vector<std::size_t>* hit_at = nullptr) {
    const std::size_t n = configs.size() / stride;
    std::size_t hits = 0, at = 0;
    // Filled before the clock starts: first touches of fresh pages inside the timed loop cost
    // ~30 ns per hit (measured on planar_arm_5.qs, where every configuration collides).
    std::size_t* record = nullptr;
    if (hit_at) hit_at->assign(n, 0), record = hit_at->data();
    const double t0 = thread_seconds();
    while (at < n) {
        const std::int64_t r = checker.first_collision(level, std::span(configs).subspan(at * stride));
        if (r < 0) break;
        at += static_cast<std::size_t>(r) + 1;
        if (record) record[hits] = at - 1;
        ++hits;
    }
    const double ns = (thread_seconds() - t0) * 1e9;
    if (hit_at) hit_at->resize(hits);
    return {ns / static_cast<double>(std::max<std::size_t>(n, 1)), hits};
}

// The whole batch through collisions(): {ns per config, the verdicts}.
template <class Checker>
std::pair<double, std::vector<std::uint8_t>> verdicts(Checker& checker, std::size_t level, std::size_t stride,
                                                      const std::vector<double>& configs) {
    std::vector<std::uint8_t> v(configs.size() / stride, 0);  // touched before the clock starts
    const double t0 = thread_seconds();
    (void)checker.collisions(level, configs, v);
    const double ns = (thread_seconds() - t0) * 1e9;
    return {ns / static_cast<double>(std::max<std::size_t>(v.size(), 1)), std::move(v)};
}

// The verdicts as the sweep's hit list.
std::vector<std::size_t> hit_list(const std::vector<std::uint8_t>& v) {
    std::vector<std::size_t> at;
    for (std::size_t i = 0; i < v.size(); ++i)
        if (v[i]) at.push_back(i);
    return at;
}

// The median of `v` (0 when empty).
double median(std::vector<double> v) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    const std::size_t h = v.size() / 2;
    return v.size() % 2 ? v[h] : 0.5 * (v[h - 1] + v[h]);
}

bool native_only = false, free_sweep = true;
int repeat = 3;

void run(const std::string& name, const Model& m, std::size_t n) {
    const std::size_t level = m.levels.size() - 1;
    const Level& l = m.levels[level];
    std::vector<double> configs(n * l.stride);
    std::mt19937_64 rng(42);
    for (std::size_t i = 0; i < n; ++i) toy::random_config(l, rng, configs.data() + i * l.stride);
    NativeChecker native(m);
    FclChecker fcl(m);
    // A warm-up pass over a slice so that both start with warm caches.
    const std::vector<double> head(configs.begin(), configs.begin() + static_cast<std::ptrdiff_t>(std::min(n, std::size_t{1000}) * l.stride));
    (void)sweep(native, level, l.stride, head);
    if (!native_only) (void)sweep(fcl, level, l.stride, head);
    // Each timed pass runs `repeat` times, native and FCL in turn, and each figure is the median:
    // on a shared machine single passes moved by up to 30% (FCL more than native).
    std::vector<double> native_sweep, fcl_sweep, native_every, fcl_every, native_free_ns, fcl_free_ns;
    std::vector<std::size_t> native_at, fcl_at;
    std::size_t native_hits = 0;
    bool same = true;
    for (int r = 0; r < repeat; ++r) {
        std::vector<std::size_t> at;
        const auto [ns, hits] = sweep(native, level, l.stride, configs, &at);
        native_sweep.push_back(ns);
        native_hits = hits;
        same = same && (r == 0 || at == native_at);
        native_at = std::move(at);
        if (!native_only) {
            const auto [f_ns, f_hits] = sweep(fcl, level, l.stride, configs, &fcl_at);
            fcl_sweep.push_back(f_ns);
            same = same && fcl_at == native_at;
        }
    }
    for (int r = 0; r < repeat; ++r) {
        const auto [ns, v] = verdicts(native, level, l.stride, configs);
        native_every.push_back(ns);
        same = same && hit_list(v) == native_at;
        if (!native_only) {
            const auto [f_ns, f_v] = verdicts(fcl, level, l.stride, configs);
            fcl_every.push_back(f_ns);
            same = same && f_v == v;
        }
    }
    // The collision-free configurations alone, back to back (one call, no hit to stop at):
    // they cost the most, since every body and pair has to be cleared.
    std::vector<double> free_configs;
    free_configs.reserve(configs.size());
    for (std::size_t i = 0, h = 0; i < n; ++i) {
        if (h < native_at.size() && native_at[h] == i) {
            ++h;
            continue;
        }
        free_configs.insert(free_configs.end(), configs.begin() + static_cast<std::ptrdiff_t>(i * l.stride),
                            configs.begin() + static_cast<std::ptrdiff_t>((i + 1) * l.stride));
    }
    bool free_ok = true;
    if (free_sweep && !free_configs.empty() && l.stride > 0) {
        for (int r = 0; r < repeat; ++r) {
            const auto [a, ha] = sweep(native, level, l.stride, free_configs);
            native_free_ns.push_back(a);
            free_ok = free_ok && ha == 0;
            if (!native_only) {
                const auto [b, hb] = sweep(fcl, level, l.stride, free_configs);
                fcl_free_ns.push_back(b);
                free_ok = free_ok && hb == 0;
            }
        }
    }
    const double native_ns = median(native_sweep), fcl_ns = median(fcl_sweep);
    const double native_all_ns = median(native_every), fcl_all_ns = median(fcl_every);
    const double native_free = median(native_free_ns), fcl_free = median(fcl_free_ns);
    std::printf("| %s | %u | %zu | %u | %zu | %.1f%% | %.0f | %.0f | %.1fx | %.0f | %.0f | %.1fx | %.0f | %.0f | %.1fx |%s\n",
                name.c_str(), l.dimension, m.obstacles.size(), l.body_end - l.body_begin,
                std::size_t{l.pair_end - l.pair_begin}, 100.0 * static_cast<double>(native_hits) / static_cast<double>(n),
                native_ns, fcl_ns, fcl_ns / native_ns, native_all_ns, fcl_all_ns, fcl_all_ns / native_all_ns, native_free,
                fcl_free, native_free > 0 ? fcl_free / native_free : 0.0, same && free_ok ? "" : " (verdicts differ!)");
    std::fflush(stdout);
}

}  // namespace

constexpr const char* kUsage =
    "usage: bench_collision [--configs N] [--robots DIR] [--only SUBSTRING] [--native-only] [--no-free] [--repeat R]\n";

int main(int argc, char** argv) {
    std::size_t n = 100000;
    std::string robots = "robots", only;
    const std::vector<std::string_view> args = cmdline::arguments(argc, argv);
    cmdline::Reader in(args);
    const auto bad = [](const std::string& why) { return cmdline::usage_error("bench_collision", why, kUsage); };
    while (!in.done()) {
        const std::string_view a = in.next();
        if (a == "--native-only") {
            native_only = true;
        } else if (a == "--no-free") {
            free_sweep = false;
        } else if (a == "--configs" || a == "--robots" || a == "--only" || a == "--repeat") {
            const auto v = in.value();
            if (!v) return bad(std::string(a) + " needs a value");
            if (a == "--robots") {
                robots = *v;
            } else if (a == "--only") {
                only = *v;
            } else if (a == "--configs") {
                const auto c = cmdline::parse_number<std::size_t>(*v);
                if (!c) return bad("--configs takes a whole number, not '" + std::string(*v) + "'");
                n = *c;
            } else {
                const auto r = cmdline::parse_number<int>(*v);
                if (!r) return bad("--repeat takes a whole number, not '" + std::string(*v) + "'");
                repeat = std::max(1, *r);
            }
        } else {
            return bad("unknown option '" + std::string(a) + "'");
        }
    }
    if (n == 0) n = 1;
    std::printf("%zu random configurations of each full robot, median of %d passes each, native (lanes: %s for the sweep, %s for every verdict; "
                "QS_SIMD=scalar|sse2|avx2|avx512 sets both) vs FCL (%s)\n\n", n, repeat, simd_name(default_simd()),
                simd_name(default_simd_every()), FclChecker::default_solver == FclSolver::Libccd ? "GST_LIBCCD" : "GST_INDEP");
    std::printf("| scene | dof | obstacles | bodies | self pairs | colliding | native ns/config, sweep | FCL ns/config, sweep "
                "| FCL / native, sweep | native ns/config, every verdict | FCL ns/config, every verdict | FCL / native, every verdict "
                "| native ns/free config | FCL ns/free config | FCL / native, free |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    const auto wanted = [&](const std::string& name) { return only.empty() || name.find(only) != std::string::npos; };
    for (const auto& s : toy::collision_scenes())
        if (wanted(s.name)) run(s.name, s.model, n);
    std::error_code ec;
    std::vector<std::filesystem::path> files;
    for (const auto& e : std::filesystem::directory_iterator(robots, ec))
        if (e.path().extension() == ".qs") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
        if (!wanted(f.filename().string())) continue;
        auto model = compile_file(f.string());
        if (!model) {
            std::fprintf(stderr, "skipping %s:\n%s", f.string().c_str(), render(model.error()).c_str());
            continue;
        }
        run(f.filename().string(), *model, n);
    }
    return 0;
}
