// Collision throughput: the same batch of random configurations of each scene's full robot
// through the native checker and the FCL reference; prints a markdown table of nanoseconds per
// configuration (thread CPU time) and the ratio. Scenes: the toy robots among random obstacles
// (tests/support/toy_models.hpp, collision_scenes) and every robots/*.qs file as written.
//
//   bench_collision [--configs N] [--robots DIR] [--only SUBSTRING] [--native-only]
// --native-only skips FCL (for callgrind instruction counts of the native checker alone).
#include <algorithm>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "dsl/frontend.hpp"
#include "engine/collision.hpp"
#include "engine/fcl_checker.hpp"
#include "tests/support/toy_models.hpp"

using namespace qs;

namespace {

// CPU time of this thread: on a shared machine wall time also counts other processes' turns.
double thread_seconds() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Runs the whole batch through `checker`, resuming after each hit; returns {ns per config, hits}.
template <class Checker>
std::pair<double, std::size_t> sweep(Checker& checker, std::size_t level, std::size_t stride,
                                     const std::vector<double>& configs) {
    const std::size_t n = configs.size() / stride;
    std::size_t hits = 0, at = 0;
    const double t0 = thread_seconds();
    while (at < n) {
        const std::int64_t r = checker.first_collision(level, std::span(configs).subspan(at * stride));
        if (r < 0) break;
        ++hits;
        at += static_cast<std::size_t>(r) + 1;
    }
    const double ns = (thread_seconds() - t0) * 1e9;
    return {ns / static_cast<double>(n), hits};
}

bool native_only = false;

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
    const auto [native_ns, native_hits] = sweep(native, level, l.stride, configs);
    std::pair<double, std::size_t> f{0.0, native_hits};
    if (!native_only) f = sweep(fcl, level, l.stride, configs);
    const auto [fcl_ns, fcl_hits] = f;
    std::printf("| %s | %u | %zu | %u | %zu | %.1f%% | %.0f | %.0f | %.1fx |%s\n", name.c_str(), l.dimension,
                m.obstacles.size(), l.body_end - l.body_begin, std::size_t{l.pair_end - l.pair_begin},
                100.0 * static_cast<double>(native_hits) / static_cast<double>(n), native_ns, fcl_ns,
                fcl_ns / native_ns, native_hits == fcl_hits ? "" : " (verdicts differ!)");
    std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
    std::size_t n = 100000;
    std::string robots = "robots", only;
    for (int i = 1; i < argc; ++i) {
        if (!std::strcmp(argv[i], "--configs") && i + 1 < argc) n = std::strtoull(argv[++i], nullptr, 10);
        else if (!std::strcmp(argv[i], "--robots") && i + 1 < argc) robots = argv[++i];
        else if (!std::strcmp(argv[i], "--only") && i + 1 < argc) only = argv[++i];
        else if (!std::strcmp(argv[i], "--native-only")) native_only = true;
        else {
            std::fprintf(stderr, "usage: bench_collision [--configs N] [--robots DIR] [--only SUBSTRING] [--native-only]\n");
            return 2;
        }
    }
    if (n == 0) n = 1;
    std::printf("%zu random configurations of each full robot, native vs FCL (%s)\n\n", n,
                FclChecker::default_solver == FclSolver::Libccd ? "GST_LIBCCD" : "GST_INDEP");
    std::printf("| scene | dof | obstacles | bodies | self pairs | colliding | native ns/config | FCL ns/config | FCL / native |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|\n");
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
