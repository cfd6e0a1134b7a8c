// The collision checker's lane path (engine/collision/collision_lanes.hpp) against its scalar path: with
// the dispatch forced to each instruction set this CPU has, every batch must name the same first
// colliding configuration as the scalar path, and collisions() the same verdict for each one, over 10^5 uniform configurations of the full robot
// of every robots/*.qs file, the lower levels, the toy scenes (boxes, spheres, capsules, box
// bodies; the plane ones' grid broad phase keeps the scalar path, the spatial ones take the lanes
// with NearCells) and edge-like batches of nearby
// configurations. The lanes compute the scalar path's bits: no tolerance, any difference fails.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "dsl/frontend.hpp"
#include "engine/collision/collision.hpp"
#include "tools/scenes/toy_models.hpp"

using namespace qs;

namespace {

constexpr SimdIsa kLaneIsas[] = {SimdIsa::Sse2, SimdIsa::Avx2, SimdIsa::Avx512};

// A checker on `isa` (one the CPU has).
NativeChecker checker_on(const Model& m, SimdIsa isa) {
    NativeChecker c(m);
    REQUIRE(c.set_simd(isa));
    return c;
}

// Per configuration, whether it collides: the scalar path, one configuration per call.
std::vector<std::uint8_t> scalar_verdicts(const Model& m, std::size_t level, const std::vector<double>& configs) {
    NativeChecker c = checker_on(m, SimdIsa::Scalar);
    const std::size_t stride = m.levels[level].stride;
    std::vector<std::uint8_t> v(configs.size() / stride);
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = !c.is_free(level, configs.data() + i * stride);
    return v;
}

// Runs the configurations through `isa` in batches (random sizes 1..40, and the whole rest, as
// tools/bench_collision does), resuming after each hit; returns the mismatches against `truth`.
std::size_t mismatches(const Model& m, std::size_t level, const std::vector<double>& configs,
                       const std::vector<std::uint8_t>& truth, SimdIsa isa, std::uint64_t seed) {
    NativeChecker c = checker_on(m, isa);
    const std::size_t stride = m.levels[level].stride, n = truth.size();
    std::mt19937_64 rng(seed);
    std::size_t bad = 0;
    for (int pass = 0; pass < 2; ++pass) {
        std::size_t at = 0;
        while (at < n) {
            const std::size_t len = pass == 0 ? std::min<std::size_t>(n - at, 1 + rng() % 40) : n - at;
            const auto it = std::find(truth.begin() + static_cast<std::ptrdiff_t>(at),
                                      truth.begin() + static_cast<std::ptrdiff_t>(at + len), 1);
            const std::int64_t want = it == truth.begin() + static_cast<std::ptrdiff_t>(at + len)
                                          ? -1
                                          : static_cast<std::int64_t>(it - truth.begin()) - static_cast<std::int64_t>(at);
            const std::int64_t got = c.first_collision(level, {configs.data() + at * stride, len * stride});
            if (got != want && ++bad <= 5)
                MESSAGE(std::string(simd_name(isa)), " level ", level, " batch at ", at, " of ", len, ": lanes say ", got,
                        ", scalar ", want);
            at += want < 0 ? len : static_cast<std::size_t>(want) + 1;
        }
    }
    return bad;
}

// The same configurations through collisions() (a verdict for each), in batches of random sizes
// 1..40 (partial blocks, and single configurations on the scalar path) and then whole; returns
// the verdicts or counts that differ from `truth`.
std::size_t verdict_mismatches(const Model& m, std::size_t level, const std::vector<double>& configs,
                               const std::vector<std::uint8_t>& truth, SimdIsa isa, std::uint64_t seed) {
    NativeChecker c = checker_on(m, isa);
    const std::size_t stride = m.levels[level].stride, n = truth.size();
    std::mt19937_64 rng(seed);
    std::vector<std::uint8_t> got(n, 2);
    std::size_t bad = 0;
    for (int pass = 0; pass < 2; ++pass) {
        std::fill(got.begin(), got.end(), std::uint8_t{2});
        for (std::size_t at = 0; at < n;) {
            const std::size_t len = pass == 0 ? std::min<std::size_t>(n - at, 1 + rng() % 40) : n - at;
            const std::size_t hits = c.collisions(level, {configs.data() + at * stride, len * stride},
                                                  std::span(got).subspan(at, len));
            const auto want = static_cast<std::size_t>(std::count(truth.begin() + static_cast<std::ptrdiff_t>(at),
                                                                  truth.begin() + static_cast<std::ptrdiff_t>(at + len), 1));
            if (hits != want && ++bad <= 5)
                MESSAGE(std::string(simd_name(isa)), " level ", level, " batch at ", at, " of ", len, ": ", hits,
                        " colliding, scalar ", want);
            at += len;
        }
        for (std::size_t i = 0; i < n; ++i)
            if (got[i] != truth[i] && ++bad <= 5)
                MESSAGE(std::string(simd_name(isa)), " level ", level, " configuration ", i, ": collisions() says ",
                        int{got[i]}, ", scalar ", int{truth[i]});
    }
    return bad;
}

// Uniform configurations, then edge-like runs: 16 states interpolated linearly between two.
std::vector<double> samples(const Level& l, std::size_t n, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::vector<double> q(n * l.stride);
    for (std::size_t i = 0; i < n; ++i) toy::random_config(l, rng, q.data() + i * l.stride);
    std::vector<double> a(l.stride), b(l.stride);
    for (std::size_t e = 0; e < n / 64; ++e) {
        toy::random_config(l, rng, a.data());
        toy::random_config(l, rng, b.data());
        for (int s = 1; s <= 16; ++s)
            for (std::size_t j = 0; j < l.stride; ++j) q.push_back(a[j] + (b[j] - a[j]) * s / 16.0);
    }
    return q;
}

void agree(const std::string& name, const Model& m, std::size_t full_n, std::size_t level_n) {
    for (std::size_t level = 0; level < m.levels.size(); ++level) {
        const bool full = level + 1 == m.levels.size();
        const std::vector<double> q = samples(m.levels[level], full ? full_n : level_n, 11 + level);
        const std::vector<std::uint8_t> truth = scalar_verdicts(m, level, q);
        const auto hits = std::count(truth.begin(), truth.end(), 1);
        for (SimdIsa isa : kLaneIsas) {
            if (!simd_supported(isa)) continue;
            CAPTURE(name);
            const std::string isa_name = simd_name(isa);
            CAPTURE(isa_name);
            CHECK(mismatches(m, level, q, truth, isa, 5 + level) == 0);
            CHECK(verdict_mismatches(m, level, q, truth, isa, 7 + level) == 0);
        }
        CHECK(verdict_mismatches(m, level, q, truth, SimdIsa::Scalar, 7 + level) == 0);
        if (full) MESSAGE(name, ": ", truth.size(), " configurations, ", hits, " colliding");
    }
}

}  // namespace

TEST_CASE("the instruction sets this CPU runs") {
    CHECK(simd_supported(SimdIsa::Scalar));
    CHECK(simd_supported(SimdIsa::Sse2));
    for (SimdIsa isa : kLaneIsas) MESSAGE(std::string(simd_name(isa)), simd_supported(isa) ? ": tested" : ": not on this CPU");
    NativeChecker c(toy::planar_arm(3, 1.0, 0.05, 3.0, {}));
    CHECK(c.simd() == default_simd());
    CHECK(c.simd_every() == default_simd_every());
}

TEST_CASE("lanes and scalar agree on every robots/*.qs file") {
    const std::filesystem::path dir = std::filesystem::path(QS_SOURCE_DIR) / "robots";
    int files = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
        if (e.path().extension() != ".qs") continue;
        auto model = compile_file(e.path().string());
        REQUIRE(model);
        ++files;
        agree(e.path().filename().string(), *model, 100000, 10000);
    }
    CHECK(files >= 8);
}

TEST_CASE("lanes and scalar agree on the toy scenes") {
    for (const auto& s : toy::collision_scenes()) agree(s.name, s.model, 20000, 4000);
}
