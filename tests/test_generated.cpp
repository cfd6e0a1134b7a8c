// Property tests over generated problems (issue 15): random robots, worlds, quotient spaces and
// sequences written as `.qs` files (tests/support/problem_gen.hpp), planned through the whole
// pipeline, each path re-checked densely by an independent checker (problem_check.hpp).
//
// Counts scale with QS_TEST_SCALE (the sanitizer pass sets 0.1). Long mode: QS_GEN_LONG=N runs N
// problems per case instead (QS_GEN_FIRST=S starts at seed S), and QS_GEN_REPORT=PATH appends
// what was tried and found there. A failing problem is written to QS_GEN_FAIL_DIR (default
// build/generated-failures) and named in the failure; kept ones in tests/generated/ replay here.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "dsl/frontend.hpp"
#include "engine/collision/fcl_checker.hpp"
#include "engine/planner/motion.hpp"
#include "engine/planner/qrrt.hpp"
#include "engine/core/space.hpp"
#include "tests/support/problem_check.hpp"
#include "tests/support/problem_gen.hpp"
#include "tests/support/problem_run.hpp"

namespace fs = std::filesystem;
using namespace qs::gen;

namespace {

long env_long(const char* name, long fallback) {
    const char* s = std::getenv(name);
    return s && *s ? std::atol(s) : fallback;
}

std::string fail_dir() {
    const char* d = std::getenv("QS_GEN_FAIL_DIR");
    return d && *d ? d : QS_BINARY_DIR "/generated-failures";
}

struct Campaign {
    std::string name;
    long problems = 0, solved = 0, failed = 0;
    std::uint64_t dense_states = 0;
    std::vector<std::pair<std::string, long>> features;
    std::map<std::string, long> failures;  // by property
    std::vector<std::string> kept;         // failing files, the first few
    double seconds = 0;

    void report() const {
        const char* path = std::getenv("QS_GEN_REPORT");
        if (!path || !*path) return;
        std::ofstream out(path, std::ios::app);
        out << "case " << name << "\nproblems " << problems << "\nsolved " << solved << "\nfailed " << failed
            << "\ndense_states " << dense_states << "\nseconds " << seconds << "\n";
        for (const auto& [k, v] : failures) out << "failure." << k << " " << v << "\n";
        for (const auto& [k, v] : features) out << "feature." << k << " " << v << "\n";
        for (const auto& f : kept) out << "kept " << f << "\n";
    }
};

// Runs `count` problems of one mode; every failure is a kept file named in a CHECK message.
void campaign(const char* name, const GenOptions& gen, RunOptions run, long count, std::uint64_t first, long repeat_every) {
    Campaign c;
    c.name = name;
    const long n = env_long("QS_GEN_LONG", 0) > 0 ? env_long("QS_GEN_LONG", 0) : count;
    first = static_cast<std::uint64_t>(env_long("QS_GEN_FIRST", static_cast<long>(first)));
    const auto t0 = std::chrono::steady_clock::now();
    for (long i = 0; i < n; ++i) {
        const std::uint64_t seed = first + static_cast<std::uint64_t>(i);
        GenProblem p = generate(seed, gen);
        const std::string text = to_qs(p);
        run.repeat = repeat_every > 0 && i % repeat_every == 0;
        const RunOutcome o = run_problem(p, text, run);
        ++c.problems;
        c.solved += o.solved;
        c.dense_states += o.dense_states;
        count_features(p, c.features);
        if (o.failure.empty()) continue;
        ++c.failed;
        ++c.failures[o.property];
        const std::string file = keep_failure(fail_dir(), p.mode + "_" + std::to_string(seed), text);
        if (c.kept.size() < 50) c.kept.push_back(file + " (" + o.property + ")");
        if (c.failed <= 10) FAIL_CHECK("generated problem " << file << " (mode " << p.mode << ", seed " << seed << "): " << o.failure);
    }
    c.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    MESSAGE(std::string(name) << ": " << c.problems << " problems, " << c.solved << " solved, " << c.failed << " failed, " << c.dense_states
                 << " dense states, " << c.seconds << " s");
    c.report();
    CHECK(c.failed == 0);
}

}  // namespace

TEST_CASE("generated problems in an empty world are solved, and their paths re-check") {
    GenOptions g;
    g.obstacles = false;
    RunOptions r;
    r.require_solved = true;
    campaign("empty world", g, r, scaled(200), 1, 4);
}

TEST_CASE("generated problems with obstacles: every path passes the dense independent re-check") {
    GenOptions g;
    RunOptions r;
    campaign("obstacles", g, r, scaled(500), 100000, 5);
}

TEST_CASE("kept generated problems replay (tests/generated)") {
    std::vector<fs::path> files;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator("tests/generated", ec))
        if (e.path().extension() == ".qs") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const fs::path& f : files) {
        std::ifstream in(f, std::ios::binary);
        std::stringstream ss;
        ss << in.rdbuf();
        const std::string text = ss.str();
        // The first line names the generator's mode and seed; the problem is regenerated from them
        // so that the re-check has the generator's own description.
        std::string mode;
        std::uint64_t seed = 0;
        {
            std::istringstream head(text.substr(0, text.find('\n')));
            std::string hash, qsgen, m, s;
            head >> hash >> qsgen >> m >> s;
            REQUIRE_MESSAGE(qsgen == "qsgen", f.string() << " does not start with `# qsgen mode=M seed=S`");
            mode = m.substr(5);
            seed = std::stoull(s.substr(5));
        }
        GenOptions g;
        g.obstacles = mode != "free";
        g.ompl_compatible = mode == "ompl";
        const GenProblem p = generate(seed, g);
        REQUIRE_MESSAGE(to_qs(p) == text, f.string() << ": the generator no longer writes this file from its seed; "
                                                        "regenerate it (tests/generated/README.md)");
        RunOptions r;
        r.require_solved = mode == "free";
        r.repeat = true;
        const RunOutcome o = run_problem(p, text, r);
        CHECK_MESSAGE(o.failure.empty(), f.string() << ": " << o.failure);
    }
    MESSAGE(files.size() << " kept files replayed");
}

// The re-check must be able to fail: a path with a waypoint inside an obstacle, and a path whose
// waypoints are all free but whose segment crosses an obstacle, are refused; and wherever the
// engine's own FCL check finds a path in collision, the re-check does too.
TEST_CASE("the dense re-check refuses paths that collide") {
    GenOptions g;
    g.max_obstacles = 24;
    long into = 0, crossing = 0, agreed = 0;
    for (std::uint64_t seed = 500000; seed < 500000 + static_cast<std::uint64_t>(scaled(40)); ++seed) {
        const GenProblem p = generate(seed, g);
        if (p.obstacles.empty()) continue;
        ProblemChecker check(p);
        const std::vector<double> s = check.storage(p.start), e = check.storage(p.goal);
        // A straight start -> goal path, checked by the engine's FCL checker at a fine step too.
        auto model = qs::compile_source("generated.qs", to_qs(p));
        REQUIRE(model);
        qs::FclChecker fcl(*model);
        const qs::Metric m = qs::metric_for(model->full_level());
        std::vector<double> path = s;
        path.insert(path.end(), e.begin(), e.end());
        const auto fault = qs::check_path(fcl, m, model->levels.size() - 1, path, s.data(), e.data(), 1e-4 * m.extent);
        const std::string mine = check.check_path(path, s, e);
        // Compared only where both interpolate the same way: the engine moves every coordinate its
        // metric wraps the short way, the docs only continuous joints (defect 2 of issue 15).
        std::size_t wrapped = 0, continuous = 0;
        for (qs::CoordKind k : m.kind) wrapped += k == qs::CoordKind::Wrapped;
        for (const auto& l : p.links) continuous += l.joint.kind == Joint::Continuous;
        if (p.base.kind == Base::Planar) ++continuous;
        const bool collides = fault && (fault->kind == qs::PathFault::Kind::Segment || fault->kind == qs::PathFault::Kind::FirstState);
        if (collides && wrapped == continuous) {
            CHECK_MESSAGE(!mine.empty(), "seed " << seed << ": the engine's FCL check finds the straight path in collision, the re-check not");
            agreed += !mine.empty();
            ++crossing;
        }
        // A waypoint moved into collision (a random configuration the re-check's state test refuses).
        qs::gen::GenRng r{seed};
        for (int t = 0; t < 200; ++t) {
            std::vector<double> w = p.start;
            for (double& v : w) v += r.uniform(-1, 1);
            std::vector<double> q = check.storage(w);
            if (check.check_state(q.data()).empty()) continue;
            std::vector<double> bad = s;
            bad.insert(bad.end(), q.begin(), q.end());
            bad.insert(bad.end(), e.begin(), e.end());
            CHECK(!check.check_path(bad, s, e).empty());
            ++into;
            break;
        }
    }
    MESSAGE(into << " paths through a bad waypoint, " << crossing << " straight paths the engine finds colliding (" << agreed << " agreed)");
    CHECK(into > 0);
    CHECK(crossing > 0);
}
