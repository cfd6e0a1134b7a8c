// `qsplan FILE.qs` and `qsplan verify` end to end, as a user runs them: exit codes, output
// files, determinism, and verification catching a broken path.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "tests/support/cli_run.hpp"

namespace fs = std::filesystem;

namespace {

// The binary under test, through the shared runner (tests/support/cli_run.hpp).
using qs::test::Run;
Run run(const std::string& args) { return qs::test::run(QS_QSPLAN, args); }
fs::path scratch() { return qs::test::scratch(); }
using qs::test::read_json;
using qs::test::write;

// A 4-link arm that must fold under a box; `bx` moves a second box onto the start for tests.
const char* kArm = R"(
let bx = 5
world plane {
  bounds (-3, -3) (6, 3)
  box block { at (1.2, 0.9) size (0.5, 0.5) }
  box mover { at (bx, 0) size (0.2, 0.2) }
}
robot arm {
  base fixed { at (0, 0) body disk 0.05 }
  repeat 4 link l {
    joint revolute (-150 deg, 150 deg)
    body capsule 0.5 radius 0.03
    next 0.5
  }
}
quotients arm {
  R1 = keep 1 links
  R2 = keep 2 links
}
problem {
  start (0, 0, 0, 0)
  goal (80 deg, 0, 0, 0)
  sequence best = R1 R2 arm
  sequence rrt = arm
  time 30 s
  seed 1
}
)";

// One link between two walls: the goal (pointing up, clear of the walls) is out of reach.
const char* kStuck = R"(
world plane {
  bounds (-3, -3) (3, 3)
  box wall { at (1.0, 0.45) size (1.6, 0.1) }
  box floor { at (1.0, -0.45) size (1.6, 0.1) }
}
robot arm {
  base fixed { at (0, 0) body disk 0.05 }
  link l1 {
    joint revolute (-150 deg, 150 deg)
    body capsule 1.0 radius 0.03
  }
}
problem {
  start (0)
  goal (90 deg)
  time 60 s
}
)";

// After the exec (the forked test process catches SIGINT itself), with qsplan's handler in place.
bool catches_sigint(pid_t pid) {
    std::ifstream cmdline("/proc/" + std::to_string(pid) + "/cmdline");
    std::string argv0;
    std::getline(cmdline, argv0, '\0');
    if (argv0 != QS_QSPLAN) return false;
    std::ifstream status("/proc/" + std::to_string(pid) + "/status");
    std::string line;
    while (std::getline(status, line))
        if (line.rfind("SigCgt:", 0) == 0) return (std::stoull(line.substr(7), nullptr, 16) >> (SIGINT - 1)) & 1;
    return false;
}

}  // namespace

TEST_CASE("plan, write, verify; same seed same path") {
    const std::string qs = write("arm.qs", kArm);
    const std::string out1 = (scratch() / "a.json").string(), out2 = (scratch() / "b.json").string();
    Run r = run(qs + " --out " + out1 + " --seed 4");
    INFO(r.out);
    REQUIRE(r.status == 0);
    CHECK(r.out.find("solved in") != std::string::npos);
    CHECK(r.out.find("path length") != std::string::npos);
    const auto j = read_json(out1);
    CHECK(j["solved"] == true);
    CHECK(j["seed"] == 4);
    CHECK(j["checker"] == "native");
    CHECK(j["sequence"]["name"] == "best");
    CHECK(j["sequence"]["levels"].size() == 3);
    CHECK(j["levels"].size() == 3);
    CHECK(j["levels"][2]["dimension"] == 4);
    CHECK(j["path"].size() >= 2);
    CHECK(j["path"][0].size() == 4);
    CHECK(j["path_length"].get<double>() <= j["path_length_raw"].get<double>());
    CHECK_FALSE(fs::exists(out1 + ".tmp." + std::to_string(::getpid())));

    Run v = run("verify " + qs + " " + out1);
    INFO(v.out);
    CHECK(v.status == 0);
    CHECK(v.out.find("path certified:") != std::string::npos);
    // The result records how it was validated and what its certificate proves.
    CHECK(j["motion"] == "certified");
    CHECK(j["clearance"] == 0.0);
    CHECK(j["certificate"]["proven_clearance"].get<double>() > 0);
    CHECK(j["certificate"]["certified_edges"].get<double>() > 0);
    Run vs0 = run("verify " + qs + " " + out1 + " --sampled");
    INFO(vs0.out);
    CHECK(vs0.status == 0);
    CHECK(vs0.out.find("path valid:") != std::string::npos);

    REQUIRE(run(qs + " --out " + out2 + " --seed 4").status == 0);
    CHECK(read_json(out2)["path"] == j["path"]);

    // Plain RRT, the FCL checker, no shortcutting.
    Run k1 = run(qs + " --out " + out2 + " --sequence rrt --checker fcl --no-simplify --seed 2");
    INFO(k1.out);
    REQUIRE(k1.status == 0);
    const auto j2 = read_json(out2);
    CHECK(j2["levels"].size() == 1);
    CHECK(j2["path_length"] == j2["path_length_raw"]);
    CHECK(run("verify " + qs + " " + out2).status == 0);

    // --set values are recorded, and verify applies them to check the scene that was planned.
    Run s = run(qs + " --out " + out2 + " --set bx=-2.5");
    REQUIRE(s.status == 0);
    CHECK(read_json(out2)["overrides"][0]["name"] == "bx");
    Run vs = run("verify " + qs + " " + out2);
    INFO(vs.out);
    CHECK(vs.status == 0);
    CHECK(vs.out.find("applying --set bx=-2.5") != std::string::npos);
}

TEST_CASE("verify rejects a path through an obstacle (exit 1) and bad files (exit 2)") {
    const std::string qs = write("arm.qs", kArm);
    const std::string good = (scratch() / "good.json").string();
    REQUIRE(run(qs + " --out " + good).status == 0);
    auto j = read_json(good);

    // Straight from start to goal: the arm swings through the block.
    auto straight = j;
    straight["path"] = {j["path"].front(), j["path"].back()};
    const std::string bad = write("straight.json", straight.dump());
    Run v = run("verify " + qs + " " + bad);
    INFO(v.out);
    CHECK(v.status == 1);
    CHECK(v.out.find("segment 0") != std::string::npos);
    CHECK(v.out.find("box block") != std::string::npos);

    // A path that does not end at the goal.
    auto shortened = j;
    shortened["path"] = {j["path"].front(), j["path"].front()};
    CHECK(run("verify " + qs + " " + write("short.json", shortened.dump())).status == 1);

    CHECK(run("verify " + qs + " " + write("trunc.json", j.dump().substr(0, 40))).status == 2);
    auto wrong_dim = j;
    wrong_dim["path"][0] = {0, 0, 0};
    Run w = run("verify " + qs + " " + write("dim.json", wrong_dim.dump()));
    CHECK(w.status == 2);
    CHECK(w.out.find("4 numbers") != std::string::npos);
    auto outside = j;
    outside["path"][1][0] = 4.0;  // beyond the joint's 150 degrees
    Run o = run("verify " + qs + " " + write("out.json", outside.dump()));
    CHECK(o.status == 2);
    CHECK(o.out.find("outside") != std::string::npos);
    CHECK(run("verify " + qs + " " + (scratch() / "missing.json").string()).status == 2);
}

TEST_CASE("bad input exits 2 with a clear message") {
    const std::string qs = write("arm.qs", kArm);
    Run s = run(qs + " --sequence nope");
    CHECK(s.status == 2);
    CHECK(s.out.find("best") != std::string::npos);
    CHECK(s.out.find("rrt") != std::string::npos);

    Run c = run(qs + " --set bx=0.75");
    CHECK(c.status == 2);
    CHECK(c.out.find("start is in collision: body") != std::string::npos);
    CHECK(c.out.find("box mover") != std::string::npos);

    const std::string broken = write("broken.qs", "world plane { bounds (0, 0) }\nrobot");
    CHECK(run(broken).status == 2);
    CHECK(run(qs + " --checker gpu").status == 2);
    CHECK(run(qs + " --seed minus-one").status == 2);
    Run f = run(qs + " --fiber-base edges");
    CHECK(f.status == 2);
    CHECK(f.out.find("--fiber-base is vertex or edge") != std::string::npos);
}

namespace {

// A name-valued setting and its option: `--OPTION ON` on the plain file and `SETTING ON` in the
// file plan the same path for one seed, `--OPTION OFF` overrides the file (another plan), the
// result records the value, and the path verifies.
void check_setting_option(const char* option, const char* setting, const char* on, const char* off) {
    INFO(option);
    const std::string qs = write("arm.qs", kArm);
    std::string on_text = kArm;
    on_text.replace(on_text.rfind('}'), 1, "  " + std::string(setting) + " " + on + "\n}");
    const std::string qs_on = write(std::string("arm_") + on + ".qs", on_text);
    const std::string a = (scratch() / "oa.json").string(), b = (scratch() / "ob.json").string(),
                      c = (scratch() / "oc.json").string();
    REQUIRE(run(qs + " --out " + a + " --seed 3 " + option + " " + on).status == 0);
    REQUIRE(run(qs_on + " --out " + b + " --seed 3").status == 0);
    REQUIRE(run(qs_on + " --out " + c + " --seed 3 " + option + " " + off).status == 0);
    const auto ja = read_json(a), jb = read_json(b), jc = read_json(c);
    CHECK(ja[setting] == on);
    CHECK(jb[setting] == on);
    CHECK(jc[setting] == off);
    CHECK(ja["path"] == jb["path"]);
    CHECK(ja["iterations"] == jb["iterations"]);
    CHECK(ja["iterations"] != jc["iterations"]);  // deterministic: these two plans differ
    CHECK(run("verify " + qs + " " + a).status == 0);
}

}  // namespace

TEST_CASE("--fiber-base and --extend: recorded, override the file's setting, the same path per seed") {
    check_setting_option("--fiber-base", "fiber_base", "edge", "vertex");
    check_setting_option("--extend", "extend", "partial", "whole");
    Run f = run(write("arm.qs", kArm) + " --extend some");
    CHECK(f.status == 2);
    CHECK(f.out.find("--extend is whole or partial") != std::string::npos);
}

TEST_CASE("not solved within the limits: exit 1, the file says so") {
    const std::string qs = write("stuck.qs", kStuck);
    const std::string out = (scratch() / "stuck.json").string();
    Run r = run(qs + " --iterations 3000 --out " + out);
    INFO(r.out);
    CHECK(r.status == 1);
    CHECK(r.out.find("not solved") != std::string::npos);
    const auto j = read_json(out);
    CHECK(j["solved"] == false);
    CHECK(j["stop"] == "iterations");
    CHECK(j["path"].empty());
}

TEST_CASE("SIGINT: exit 130 and no output file") {
    const std::string qs = write("stuck.qs", kStuck);
    const std::string out = (scratch() / "int.json").string();
    const pid_t pid = ::fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
        ::execl(QS_QSPLAN, QS_QSPLAN, qs.c_str(), "--out", out.c_str(), static_cast<char*>(nullptr));
        ::_exit(127);
    }
    // Signal once the handlers are in place (Linux: SIGINT's bit in SigCgt), then a little later
    // so that planning has begun; a slow start (sanitizers, a loaded machine) cannot race it.
    for (int i = 0; i < 1000 && !catches_sigint(pid); ++i) ::usleep(10 * 1000);
    ::usleep(200 * 1000);
    ::kill(pid, SIGINT);
    int status = 0;
    REQUIRE(::waitpid(pid, &status, 0) == pid);
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 130);
    CHECK_FALSE(fs::exists(out));
}

// Issue 15's defects, each from a file a new user wrote (tests/regress/): planned by the binary
// as a user runs it, each returned path checked by `qsplan verify`.
namespace {

std::string regress(const char* name) { return std::string(QS_SOURCE_DIR) + "/tests/regress/" + name; }

}  // namespace

TEST_CASE("a free spatial body reaches goals of any orientation") {
    const std::string qs = regress("free_capsule_orientations.qs");
    const std::string out = (scratch() / "orient.json").string();
    // The goal whose quaternion's q . q rounds below 1 (never reached before), then 20 pairs with
    // uniform roll, pitch and yaw, 1 m apart, clear of the crate.
    std::vector<std::string> pairs{""};
    std::mt19937_64 rng(15);
    std::uniform_real_distribution<double> pos(0.3, 0.8), unit(-1, 1), angle(-3.14159, 3.14159), pitch(-1.5707, 1.5707);
    while (pairs.size() < 21) {
        const double s[3] = {pos(rng), pos(rng), pos(rng)};
        double d[3] = {std::fabs(unit(rng)), std::fabs(unit(rng)), std::fabs(unit(rng))};
        const double n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        if (n < 0.1) continue;
        const double g[3] = {s[0] + d[0] / n, s[1] + d[1] / n, s[2] + d[2] / n};
        const auto near_crate = [](const double* p) {
            return std::hypot(p[0] - 1.7, p[1] - 0.3, p[2] - 0.3) < 0.35;
        };
        if (near_crate(s) || near_crate(g)) continue;
        char buf[512];
        std::snprintf(buf, sizeof buf,
                      " --set sx=%.6f --set sy=%.6f --set sz=%.6f --set sr=%.6f --set sp=%.6f --set sw=%.6f"
                      " --set gx=%.6f --set gy=%.6f --set gz=%.6f --set gr=%.6f --set gp=%.6f --set gw=%.6f",
                      s[0], s[1], s[2], angle(rng), pitch(rng), angle(rng), g[0], g[1], g[2], angle(rng), pitch(rng),
                      angle(rng));
        pairs.emplace_back(buf);
    }
    int solved = 0;
    for (const std::string& set : pairs) {
        Run r = run(qs + set + " --out " + out);
        INFO(set << "\n" << r.out);
        CHECK(r.status == 0);
        if (r.status != 0) continue;
        ++solved;
        Run v = run("verify " + qs + " " + out);
        INFO(v.out);
        CHECK(v.status == 0);
    }
    CHECK(solved == 21);
}

TEST_CASE("a revolute joint with one whole turn between its stops never turns through them") {
    const std::string qs = regress("revolute_full_turn.qs");
    const std::string out = (scratch() / "turn.json").string();
    Run c = run("check " + qs);
    CHECK(c.status == 0);
    CHECK(c.out.find("warning: revolute joint limits") != std::string::npos);
    CHECK(c.out.find("joint continuous") != std::string::npos);
    for (int seed = 1; seed <= 10; ++seed) {
        // Tree edges (no shortcuts) are at most the range, 0.2 x the extent (1.99 rad), in the
        // joint's own, unwrapped terms; a step through the stop from 170 to -170 deg is 5.9 rad.
        Run r = run(qs + " --no-simplify --seed " + std::to_string(seed) + " --out " + out);
        INFO("seed " << seed << "\n" << r.out);
        REQUIRE(r.status == 0);
        const auto path = read_json(out)["path"];
        double turned = 0;
        for (std::size_t k = 1; k < path.size(); ++k) {
            const double a = path[k - 1][0].get<double>(), b = path[k][0].get<double>();
            CHECK(std::fabs(b - a) <= 2.0);
            CHECK(std::fabs(b) <= 3.141593);
            turned += std::fabs(b - a);
        }
        CHECK(turned >= 340 * 3.14159265358979 / 180 - 1e-9);  // the long way, through 0
        // Shortcut, the path still goes round through 0 and passes the post at 0 folded.
        Run s = run(qs + " --seed " + std::to_string(seed) + " --out " + out);
        REQUIRE(s.status == 0);
        Run v = run("verify " + qs + " " + out);
        INFO(v.out);
        CHECK(v.status == 0);
    }
}

TEST_CASE("a path through a narrow gap does not graze the wall between its checked states") {
    const std::string qs = regress("free_planar_wall_gap.qs");
    const std::string out = (scratch() / "gap.json").string();
    for (int seed = 1; seed <= 3; ++seed) {  // seed 2 returned a path 1 mm inside the wall
        Run r = run(qs + " --seed " + std::to_string(seed) + " --out " + out);
        INFO("seed " << seed << "\n" << r.out);
        REQUIRE(r.status == 0);
        // Certified, and sampled 1000 times finer in the metric than the old fine check.
        Run c = run("verify " + qs + " " + out);
        INFO(c.out);
        CHECK(c.status == 0);
        CHECK(c.out.find("path certified:") != std::string::npos);
        Run v = run("verify " + qs + " " + out + " --sampled --resolution 1e-6");
        INFO(v.out);
        CHECK(v.status == 0);
    }
}

TEST_CASE("the bundled spatial snake plans from and to rotated heads") {
    const std::string qs = std::string(QS_SOURCE_DIR) + "/robots/spatial_snake.qs";
    const std::string out = (scratch() / "snake.json").string();
    const std::string turned = " --set start_rpy_r=0.4 --set start_rpy_y=1.5707963 --set goal_rpy_r=0.7"
                               " --set goal_rpy_p=-0.5 --set goal_rpy_y=1.1";
    for (int seed = 1; seed <= 3; ++seed) {
        Run r = run(qs + turned + " --sequence QRRT_3_6_10 --extend partial --iterations 60000 --seed " +
                    std::to_string(seed) + " --out " + out);
        INFO("seed " << seed << "\n" << r.out);
        REQUIRE(r.status == 0);
        const auto path = read_json(out)["path"];
        // Neither end is the identity rotation (qw = 1).
        CHECK(std::fabs(path.front()[6].get<double>()) < 0.99);
        CHECK(std::fabs(path.back()[6].get<double>()) < 0.99);
        Run v = run("verify " + qs + " " + out);
        INFO(v.out);
        CHECK(v.status == 0);
    }
}

TEST_CASE("a clearance is kept along the whole path, proven, and checked by verify") {
    const std::string qs = write("arm.qs", kArm);
    const std::string out = (scratch() / "clear.json").string();
    Run r = run(qs + " --clearance 0.05 --out " + out);
    INFO(r.out);
    REQUIRE(r.status == 0);
    CHECK(r.out.find("certified: every edge keeps at least 0.05") != std::string::npos);
    const auto j = read_json(out);
    CHECK(j["clearance"] == 0.05);
    CHECK(j["certificate"]["proven_clearance"].get<double>() >= 0.05);
    // verify takes the recorded clearance, and proves it independently.
    Run v = run("verify " + qs + " " + out);
    INFO(v.out);
    CHECK(v.status == 0);
    CHECK(v.out.find("required 0.05") != std::string::npos);
    // Asking for more than the path keeps: exit 1, naming the segment and t where the proof stops.
    Run more = run("verify " + qs + " " + out + " --clearance 0.5");
    INFO(more.out);
    CHECK(more.status == 1);
    CHECK(more.out.find("path not certified: segment ") != std::string::npos);
    CHECK(more.out.find(" at t = ") != std::string::npos);
    // A start nearer to something than the clearance: bad input, at the start statement.
    Run near = run(qs + " --clearance 0.1 --set bx=2.18");  // 0.05 beyond the arm's tip
    INFO(near.out);
    CHECK(near.status == 2);
    CHECK(near.out.find("start is ") != std::string::npos);
    CHECK(near.out.find("closer than") != std::string::npos);
    // A clearance needs certified motion.
    CHECK(run(qs + " --clearance 0.05 --motion resolution").status == 2);
    CHECK(run(qs + " --clearance -1").status == 2);
}
