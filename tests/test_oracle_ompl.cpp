// OMPL as an oracle (issue 15): on generated problems with obstacles, OMPL 1.5.2's RRT (the
// qsplan_ompl tool, one process per run) and qsplan's RRT (the full robot alone, in-process with
// the checkers the qsplan command uses) plan from the same seeds. Where OMPL solves a problem in
// most seeds within T and qsplan solves it in none within 10 T, qsplan's planner is wrong about
// something OMPL gets right: the test fails and keeps the file.
//
// Generated problems avoid what OMPL's spaces cannot hold (continuous and full-turn joints,
// tools/ompl/spaces.hpp). Counts scale with QS_TEST_SCALE; QS_GEN_LONG=N runs N problems.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "dsl/frontend.hpp"
#include "engine/collision/certified_checker.hpp"
#include "engine/collision/collision.hpp"
#include "engine/collision/fcl_checker.hpp"
#include "engine/planner/qrrt.hpp"
#include "tests/support/problem_check.hpp"
#include "tests/support/problem_gen.hpp"
#include "tests/support/problem_run.hpp"

using namespace qs::gen;

namespace {

constexpr double kOmplTime = 0.3;   // T, seconds
constexpr int kSeeds = 3;

long env_long(const char* name, long fallback) {
    const char* s = std::getenv(name);
    return s && *s ? std::atol(s) : fallback;
}

// 0 solved, 1 not solved, 2 bad input (qsplan_ompl's exit status), -1 could not run.
int ompl_rrt(const std::string& file, std::uint64_t seed) {
    const std::string cmd = std::string(QS_OMPL_TOOL) + " " + file + " --planner rrt --no-simplify --iterations 0 --time " +
                            std::to_string(kOmplTime) + " --seed " + std::to_string(seed) + " > /dev/null 2>&1";
    const int status = std::system(cmd.c_str());
    return status >= 0 && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

TEST_CASE("qsplan's RRT solves what OMPL's RRT solves, given ten times the time") {
    const long n = env_long("QS_GEN_LONG", 0) > 0 ? env_long("QS_GEN_LONG", 0) : scaled(24);
    const std::uint64_t first = static_cast<std::uint64_t>(env_long("QS_GEN_FIRST", 700000));
    const std::string dir = QS_BINARY_DIR "/generated-oracle";
    std::filesystem::create_directories(dir);
    GenOptions g;
    g.ompl_compatible = true;
    g.max_obstacles = 5;
    g.max_links = 6;
    long qualified = 0, refused = 0, failed = 0, ompl_solved = 0, qs_solved = 0;
    for (long i = 0; i < n; ++i) {
        const std::uint64_t seed = first + static_cast<std::uint64_t>(i);
        const GenProblem p = generate(seed, g);
        if (p.obstacles.empty()) continue;
        const std::string text = to_qs(p);
        const std::string file = keep_failure(dir, "ompl_" + std::to_string(seed), text);
        auto model = qs::compile_source(file, text);
        REQUIRE_MESSAGE(model, file << " does not compile");
        int ompl = 0, ours = 0;
        for (int s = 1; s <= kSeeds; ++s) {
            const int st = ompl_rrt(file, static_cast<std::uint64_t>(s));
            if (st == 2 || st < 0) {
                ++refused;
                FAIL_CHECK("qsplan_ompl refuses " << file << " (status " << st << ")");
                break;
            }
            ompl += st == 0;
        }
        if (ompl * 2 <= kSeeds) {
            std::filesystem::remove(file);
            continue;
        }
        ++qualified;
        const qs::Sequence rrt{"rrt", {static_cast<std::uint16_t>(model->levels.size() - 1)}};
        for (int s = 1; s <= kSeeds; ++s) {
            qs::Settings st = model->problem.settings;
            st.seed = static_cast<std::uint64_t>(s);
            st.iteration_limit = 0;
            st.time_limit = 10 * kOmplTime;
            st.simplify = false;
            qs::NativeChecker native(*model);
            qs::FclChecker fcl(*model);
            qs::CertifiedChecker fine(*model, fcl);
            const qs::PlanResult r = qs::plan_qrrt(*model, rrt, st, native, fine);
            if (r.solved) {
                ProblemChecker check(p);
                const std::string bad = check.check_path(r.path, check.storage(p.start), check.storage(p.goal));
                CHECK_MESSAGE(bad.empty(), file << " seed " << s << ": " << bad);
            }
            ours += r.solved;
        }
        ompl_solved += ompl;
        qs_solved += ours;
        if (ours == 0) {
            ++failed;
            FAIL_CHECK("OMPL's RRT solves " << file << " in " << ompl << " of " << kSeeds << " seeds within " << kOmplTime
                                            << " s; qsplan's RRT in none within " << 10 * kOmplTime << " s");
        } else {
            std::filesystem::remove(file);
        }
    }
    MESSAGE(n << " problems, " << qualified << " solved by OMPL in most seeds; OMPL " << ompl_solved << ", qsplan " << qs_solved
              << " solved runs of those; " << failed << " failed, " << refused << " refused");
    CHECK(refused == 0);
}
