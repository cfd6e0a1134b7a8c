// The OMPL comparison's bridge: qsplan's levels as OMPL spaces must measure the same distances,
// convert states both ways without loss, and let OMPL's QRRT, RRT and RRT-Connect solve a qsplan
// model through a qsplan-style checker.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <ompl/base/StateSampler.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE3StateSpace.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "dsl/frontend.hpp"
#include "engine/planner/qrrt.hpp"
#include "engine/core/space.hpp"
#include "tools/scenes/toy_models.hpp"
#include "tools/ompl/run.hpp"
#include "tools/ompl/spaces.hpp"

namespace {

using namespace qs;
namespace ob = ompl::base;

const Level& level_named(const Model& m, const std::string& name) {
    for (const Level& l : m.levels)
        if (l.name == name) return l;
    FAIL("no level " << name);
    return m.levels.front();
}

std::uint16_t index_of(const Model& m, const std::string& name) {
    for (std::size_t i = 0; i < m.levels.size(); ++i)
        if (m.levels[i].name == name) return static_cast<std::uint16_t>(i);
    FAIL("no level " << name);
    return 0;
}

// Quaternions q and -q are one rotation.
double storage_gap(const Metric& metric, const std::vector<double>& a, const std::vector<double>& b) {
    double worst = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        if (metric.kind[i] == CoordKind::Quat) {
            const double d = a[i] * b[i] + a[i + 1] * b[i + 1] + a[i + 2] * b[i + 2] + a[i + 3] * b[i + 3];
            worst = std::max(worst, 1 - std::fabs(d));
            i += 3;
        } else if (metric.kind[i] == CoordKind::Wrapped) {
            worst = std::max(worst, std::fabs(wrap_angle(a[i] - b[i])));
        } else {
            worst = std::max(worst, std::fabs(a[i] - b[i]));
        }
    }
    return worst;
}

// Distances, interpolation and extent of one level, qsplan against OMPL, on random state pairs
// drawn by OMPL's own sampler.
void check_metric(const Model& model, const Level& level, int pairs) {
    CAPTURE(level.name);
    auto space = ompl_bridge::make_space(model, level);
    REQUIRE(space.has_value());
    const ob::StateSpacePtr& sp = *space;
    sp->setup();
    const Metric metric = metric_for(level);
    REQUIRE(metric.stride() == level.stride);
    CHECK(sp->getDimension() == level.dimension);
    CHECK(sp->getMaximumExtent() == doctest::Approx(metric.extent).epsilon(1e-12));

    auto sampler = sp->allocStateSampler();
    ob::State* a = sp->allocState();
    ob::State* b = sp->allocState();
    ob::State* mid = sp->allocState();
    ompl::RNG rng;
    std::vector<double> qa(level.stride), qb(level.stride), qm(level.stride), qm_ompl(level.stride);
    double worst_distance = 0, worst_interp = 0;
    for (int i = 0; i < pairs; ++i) {
        sampler->sampleUniform(a);
        // Half the pairs are near each other, where SO(2) wrap-around and slerp's small-angle
        // branch matter.
        if (i % 2) sampler->sampleUniformNear(b, a, 0.05 * sp->getMaximumExtent());
        else sampler->sampleUniform(b);
        sp->enforceBounds(b);
        ompl_bridge::to_storage(level, a, qa.data());
        ompl_bridge::to_storage(level, b, qb.data());
        const double d_ompl = sp->distance(a, b);
        const double d_qs = distance(metric, qa.data(), qb.data());
        worst_distance = std::max(worst_distance, std::fabs(d_ompl - d_qs));

        const double t = rng.uniform01();
        sp->interpolate(a, b, t, mid);
        ompl_bridge::to_storage(level, mid, qm_ompl.data());
        interpolate(metric, qa.data(), qb.data(), t, qm.data());
        worst_interp = std::max(worst_interp, storage_gap(metric, qm, qm_ompl));
    }
    CHECK(worst_distance < 1e-9);
    CHECK(worst_interp < 1e-9);
    sp->freeState(a);
    sp->freeState(b);
    sp->freeState(mid);
}

Model arm8() { return toy::planar_arm(8, 0.5, 0.05, 2.5, {2, 4}); }
Model snake4() { return toy::planar_snake(4, 0.3, {2}); }
Model snake3d4() { return toy::spatial_snake(4, 0.3, {2}); }

}  // namespace

TEST_CASE("qsplan's metric equals OMPL's on every level kind") {
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    ompl::RNG::setSeed(7);  // the first test: no OMPL RNG exists yet
    const Model arm = arm8();
    check_metric(arm, arm.full_level(), 400);          // R^8
    check_metric(arm, level_named(arm, "R2"), 200);    // R^2 of joints
    const Model snake = snake4();
    check_metric(snake, snake.full_level(), 400);      // SE2 x R^4
    check_metric(snake, level_named(snake, "R2"), 200);
    check_metric(snake, level_named(snake, "SE2"), 200);
    check_metric(snake, level_named(snake, "SE2R2"), 200);
    const Model snake3d = snake3d4();
    check_metric(snake3d, snake3d.full_level(), 400);  // SE3 x R^4
    check_metric(snake3d, level_named(snake3d, "R3"), 200);
    check_metric(snake3d, level_named(snake3d, "SE3"), 200);
}

TEST_CASE("a distance computed by hand agrees in both") {
    // SE2 x R^4: |dxy| + 0.5 |dtheta wrapped| + |djoints|.
    const Model snake = snake4();
    const Level& full = snake.full_level();
    auto space = ompl_bridge::make_space(snake, full);
    REQUIRE(space.has_value());
    const std::vector<double> qa{0, 0, 3.0, 0.1, 0, 0, 0}, qb{3, 4, -3.0, 0.1, 0, 0, 0.5};
    ob::State* a = (*space)->allocState();
    ob::State* b = (*space)->allocState();
    ompl_bridge::from_storage(full, qa.data(), a);
    ompl_bridge::from_storage(full, qb.data(), b);
    const double expected = 5 + 0.5 * (2 * kPi - 6.0) + 0.5;
    CHECK((*space)->distance(a, b) == doctest::Approx(expected).epsilon(1e-12));
    CHECK(distance(metric_for(full), qa.data(), qb.data()) == doctest::Approx(expected).epsilon(1e-12));
    (*space)->freeState(a);
    (*space)->freeState(b);
}

TEST_CASE("state conversion round-trips both ways") {
    for (const Model& m : {arm8(), snake4(), snake3d4()}) {
        for (const Level& level : m.levels) {
            CAPTURE(level.name);
            auto space = ompl_bridge::make_space(m, level);
            REQUIRE(space.has_value());
            auto sampler = (*space)->allocStateSampler();
            ob::State* s = (*space)->allocState();
            ob::State* back = (*space)->allocState();
            std::vector<double> q(level.stride), q2(level.stride);
            for (int i = 0; i < 50; ++i) {
                sampler->sampleUniform(s);
                ompl_bridge::to_storage(level, s, q.data());
                ompl_bridge::from_storage(level, q.data(), back);
                CHECK((*space)->equalStates(s, back));
                ompl_bridge::to_storage(level, back, q2.data());
                CHECK(q == q2);
            }
            (*space)->freeState(s);
            (*space)->freeState(back);
        }
    }
    // A file's 180 deg is OMPL's -pi: the same rotation, inside OMPL's bounds.
    {
        const Model snake = snake4();
        const Level& full = snake.full_level();
        auto space = ompl_bridge::make_space(snake, full);
        REQUIRE(space.has_value());
        const std::vector<double> q{1, 2, kPi, 0, 0, 0, 0};
        std::vector<double> back(full.stride);
        ob::State* s = (*space)->allocState();
        ompl_bridge::from_storage(full, q.data(), s);
        CHECK((*space)->satisfiesBounds(s));
        ompl_bridge::to_storage(full, s, back.data());
        CHECK(back[2] == -kPi);
        CHECK(distance(metric_for(full), q.data(), back.data()) == 0);
        (*space)->freeState(s);
    }
    // The storage order is qsplan's: x y theta then joints; x y z qx qy qz qw then joints.
    const Model snake3d = snake3d4();
    const Level& full = snake3d.full_level();
    auto space = ompl_bridge::make_space(snake3d, full);
    REQUIRE(space.has_value());
    const std::vector<double> q{0.5, -1, 2, 0, 0, std::sqrt(0.5), std::sqrt(0.5), 0.1, 0.2, 0.3, 0.4};
    ob::State* s = (*space)->allocState();
    ompl_bridge::from_storage(full, q.data(), s);
    const auto* se3 = s->as<ob::CompoundState>()->as<ob::SE3StateSpace::StateType>(0);
    CHECK(se3->getZ() == 2);
    CHECK(se3->rotation().z == std::sqrt(0.5));
    CHECK(se3->rotation().w == std::sqrt(0.5));
    CHECK(s->as<ob::CompoundState>()->as<ob::RealVectorStateSpace::StateType>(1)->values[3] == 0.4);
    (*space)->freeState(s);
}

TEST_CASE("levels and sequences OMPL cannot express are rejected with a reason") {
    Model arm = toy::planar_arm(3, 0.5, 0.05, 2.0, {2});
    Level& full = arm.levels.back();
    full.lower[2] = -kPi;
    full.upper[2] = kPi;  // a revolute joint with a whole turn between its stops: R^n holds it
    CHECK(ompl_bridge::make_space(arm, full).has_value());
    full.continuous = {0, 0, 1};  // a continuous joint: qsplan wraps it, OMPL's R^n cannot
    auto space = ompl_bridge::make_space(arm, full);
    REQUIRE_FALSE(space.has_value());
    CHECK(space.error().find("l3") != std::string::npos);
    CHECK(space.error().find("SO(2)") != std::string::npos);

    const Model snake = snake4();
    const auto r2 = index_of(snake, "R2"), se2 = index_of(snake, "SE2"), se2r2 = index_of(snake, "SE2R2");
    const auto top = static_cast<std::uint16_t>(snake.levels.size() - 1);
    CHECK(ompl_bridge::check_sequence(snake, {r2, se2, se2r2, top}).has_value());
    CHECK(ompl_bridge::check_sequence(snake, {r2, top}).has_value());
    CHECK(ompl_bridge::check_sequence(snake, {se2, top}).has_value());
    CHECK_FALSE(ompl_bridge::check_sequence(snake, {se2, r2, top}).has_value());
    CHECK_FALSE(ompl_bridge::check_sequence(snake, {se2r2, se2r2, top}).has_value());
    CHECK_FALSE(ompl_bridge::check_sequence(snake, {r2, se2}).has_value());  // must end with the robot
}

namespace {

// A configuration-space wall on the first two joints: crossing q0 = 0 needs q1 < -0.8. It only
// reads coordinates every level has, so a collision of a smaller level implies one of a larger.
struct WallChecker {
    std::uint64_t count = 0;
    bool is_free(std::size_t /*level*/, const double* q) {
        ++count;
        return !(std::fabs(q[0]) < 0.15 && q[1] > -0.8);
    }
    [[nodiscard]] std::uint64_t checks() const { return count; }
};

struct Outcome {
    int solved = 0;
    unsigned long long nodes = 0, checks = 0;
    int path_ok = 0;
    std::vector<double> ranges;
};

// Whether every state OMPL's full space interpolates on the path's edges, `step` (a fraction of
// the space's extent) apart or closer, is free.
bool edges_free(const Model& model, const std::vector<std::vector<double>>& path, WallChecker& checker,
                double step) {
    const Level& full = model.full_level();
    auto space = ompl_bridge::make_space(model, full);
    if (!space) return false;
    (*space)->setup();
    ob::State *a = (*space)->allocState(), *b = (*space)->allocState(), *x = (*space)->allocState();
    std::vector<double> q(full.stride);
    bool ok = true;
    for (std::size_t i = 0; ok && i + 1 < path.size(); ++i) {
        ompl_bridge::from_storage(full, path[i].data(), a);
        ompl_bridge::from_storage(full, path[i + 1].data(), b);
        const double n = std::ceil((*space)->distance(a, b) / (step * (*space)->getMaximumExtent()));
        for (double k = 1; ok && k < n; ++k) {
            (*space)->interpolate(a, b, k / n, x);
            ompl_bridge::to_storage(full, x, q.data());
            ok = checker.is_free(0, q.data());
        }
    }
    for (ob::State* s : {a, b, x}) (*space)->freeState(s);
    return ok;
}

// OMPL's QRRT leaks its hierarchy and keeps a static counter, so each run lives in a child
// process that reports through a pipe and leaves with _exit (no leak report, no shared state).
Outcome run_in_child(const Model& model, const ompl_bridge::RunOptions& options) {
    int fds[2];
    REQUIRE(pipe(fds) == 0);
    const pid_t pid = fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
        close(fds[0]);
        WallChecker checker;
        auto result = ompl_bridge::run_ompl(model, checker, options);
        std::ostringstream out;
        if (!result) {
            out << "error " << result.error();
        } else {
            // The path runs from start to goal through free configurations only.
            bool ok = result->solved && !result->path.empty() && result->path.front() == model.problem.start;
            const Metric metric = metric_for(model.full_level());
            if (ok) ok = distance(metric, result->path.back().data(), model.problem.goal.data()) < 1e-9;
            for (const auto& q : result->path) ok = ok && checker.is_free(0, q.data());
            // And so do its edges, as OMPL's full space interpolates them, at a tenth of the
            // validity resolution (0.1% of the extent).
            if (ok) ok = edges_free(model, result->path, checker, model.problem.settings.resolution / 10);
            out << "ok " << result->solved << ' ' << result->nodes << ' ' << result->validity_checks << ' ' << ok;
            for (double r : result->range_per_level) out << ' ' << r;
        }
        const std::string text = out.str();
        (void)!write(fds[1], text.data(), text.size());
        close(fds[1]);
        _exit(0);
    }
    close(fds[1]);
    std::string text;
    char buf[512];
    for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) > 0;) text.append(buf, static_cast<std::size_t>(n));
    close(fds[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    REQUIRE(WIFEXITED(status));
    INFO(text);
    std::istringstream in(text);
    std::string tag;
    in >> tag;
    REQUIRE(tag == "ok");
    Outcome o;
    in >> o.solved >> o.nodes >> o.checks >> o.path_ok;
    for (double r; in >> r;) o.ranges.push_back(r);
    return o;
}

Model wall_arm() {
    Model m = toy::planar_arm(4, 0.5, 0.05, 2.0, {2});
    m.problem.start = {-1, 0, 0, 0};
    m.problem.goal = {1, 0, 0.5, 0};
    m.problem.settings.time_limit = 20;
    return m;
}

}  // namespace

TEST_CASE("OMPL's QRRT, RRT and RRT-Connect solve a toy problem through the bridge") {
    const Model m = wall_arm();
    const auto r2 = index_of(m, "R2"), top = static_cast<std::uint16_t>(m.levels.size() - 1);
    ompl_bridge::RunOptions options;
    options.time_limit = m.problem.settings.time_limit;

    SUBCASE("QRRT over R2 then the arm, each level with OMPL's default range") {
        options.planner = ompl_bridge::PlannerKind::Qrrt;
        options.levels = {r2, top};
        const Outcome o = run_in_child(m, options);
        CHECK(o.solved == 1);
        CHECK(o.path_ok == 1);
        CHECK(o.nodes > 2);
        CHECK(o.checks > o.nodes);
        REQUIRE(o.ranges.size() == 2);
        CHECK(o.ranges[0] == doctest::Approx(0.2 * metric_for(m.levels[r2]).extent));
        CHECK(o.ranges[1] == doctest::Approx(0.2 * metric_for(m.levels[top]).extent));
    }
    SUBCASE("QRRT takes the file's range on every level") {
        Model m2 = m;
        m2.problem.settings.range = 0.3;
        options.planner = ompl_bridge::PlannerKind::Qrrt;
        options.levels = {r2, top};
        const Outcome o = run_in_child(m2, options);
        CHECK(o.solved == 1);
        CHECK(o.path_ok == 1);
        REQUIRE(o.ranges.size() == 2);
        CHECK(o.ranges[0] == 0.3);
        CHECK(o.ranges[1] == 0.3);
    }
    SUBCASE("RRT") {
        options.planner = ompl_bridge::PlannerKind::Rrt;
        options.levels = {top};
        const Outcome o = run_in_child(m, options);
        CHECK(o.solved == 1);
        CHECK(o.path_ok == 1);
        CHECK(o.nodes > 2);
        REQUIRE(o.ranges.size() == 1);
        CHECK(o.ranges[0] == doctest::Approx(0.2 * metric_for(m.levels[top]).extent));
    }
    SUBCASE("RRT-Connect") {
        options.planner = ompl_bridge::PlannerKind::RrtConnect;
        options.levels = {top};
        const Outcome o = run_in_child(m, options);
        CHECK(o.solved == 1);
        CHECK(o.path_ok == 1);
    }
    SUBCASE("QRRT through every SE2 projection OMPL infers: R2, SE2, SE2 x R^2, SE2 x R^4") {
        // The wall reads x and y, which every level of a free-flying snake starts with.
        Model snake = snake4();
        snake.problem.start = {-1, 0, 0, 0, 0, 0, 0};
        snake.problem.goal = {1, 0, 1, 0.3, 0, 0, 0};
        options.planner = ompl_bridge::PlannerKind::Qrrt;
        options.levels = {index_of(snake, "R2"), index_of(snake, "SE2"), index_of(snake, "SE2R2"),
                          static_cast<std::uint16_t>(snake.levels.size() - 1)};
        const Outcome o = run_in_child(snake, options);
        CHECK(o.solved == 1);
        CHECK(o.path_ok == 1);
        CHECK(o.ranges.size() == 4);
    }
    SUBCASE("QRRT through every SE3 projection OMPL infers: R3, SE3, SE3 x R^2, SE3 x R^4") {
        Model snake = snake3d4();
        snake.problem.start = {-1, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0};
        snake.problem.goal = {1, 0, 0.5, 0, 0, std::sqrt(0.5), std::sqrt(0.5), 0.2, 0, 0, 0};
        options.planner = ompl_bridge::PlannerKind::Qrrt;
        options.levels = {index_of(snake, "R3"), index_of(snake, "SE3"), index_of(snake, "SE3R2"),
                          static_cast<std::uint16_t>(snake.levels.size() - 1)};
        const Outcome o = run_in_child(snake, options);
        CHECK(o.solved == 1);
        CHECK(o.path_ok == 1);
    }
    SUBCASE("an unsolvable problem is reported unsolved, not as an error") {
        Model closed = m;
        for (Level& l : closed.levels) l.lower[1] = -0.7;  // the wall below is closed: q1 >= -0.8
        options.iteration_limit = 2000;
        options.planner = ompl_bridge::PlannerKind::Rrt;
        options.levels = {top};
        const Outcome o = run_in_child(closed, options);
        CHECK(o.solved == 0);
        CHECK(o.nodes > 1);
    }
}

// `qsplan bench --vs-ompl` hands OMPL every sequence it enumerates: on every bundled robot each
// level must become an OMPL space, the start and goal must lie in OMPL's bounds (a heading of
// 180 deg is -pi in OMPL's SO(2), whose range is [-pi, pi)), and every sequence qsplan plans
// must be one whose projections OMPL infers.
TEST_CASE("every bundled robot and every sequence qsplan plans has its OMPL form") {
    namespace fs = std::filesystem;
    int files = 0;
    for (const auto& entry : fs::directory_iterator(std::string(QS_SOURCE_DIR) + "/robots")) {
        if (entry.path().extension() != ".qs") continue;
        CAPTURE(entry.path().string());
        auto model = compile_file(entry.path().string(), CompileOptions{});
        REQUIRE(model.has_value());
        ++files;
        const Level& full = model->full_level();
        for (const Level& l : model->levels) {
            CAPTURE(l.name);
            REQUIRE(ompl_bridge::make_space(*model, l).has_value());
        }
        auto space = ompl_bridge::make_space(*model, full);
        (*space)->setup();
        ob::State* s = (*space)->allocState();
        for (const auto* q : {&model->problem.start, &model->problem.goal}) {
            ompl_bridge::from_storage(full, q->data(), s);
            CHECK((*space)->satisfiesBounds(s));
            std::vector<double> back(full.stride);
            ompl_bridge::to_storage(full, s, back.data());
            CHECK(storage_gap(metric_for(full), back, *q) < 1e-12);
        }
        (*space)->freeState(s);
        // Every subset of the quotients, in level order, that qsplan accepts.
        const std::size_t J = model->levels.size() - 1;
        int accepted = 0;
        for (std::uint32_t mask = 0; mask < (1u << J); ++mask) {
            Sequence seq;
            for (std::size_t k = 0; k < J; ++k)
                if (mask & (1u << k)) seq.levels.push_back(static_cast<std::uint16_t>(k));
            seq.levels.push_back(static_cast<std::uint16_t>(J));
            if (!qs::check_sequence(*model, seq)) continue;
            ++accepted;
            const auto ok = ompl_bridge::check_sequence(*model, seq.levels);
            CHECK_MESSAGE(ok.has_value(), (ok ? std::string() : ok.error()));
        }
        CHECK(accepted == (1 << J));
    }
    CHECK(files >= 8);
}

#ifdef QS_OMPL_TOOL
namespace {

struct ToolRun {
    int exit_code = -1;
    nlohmann::json out;
};

// The tool as `qsplan bench --vs-ompl` runs it: one process per run, the result in a JSON file.
ToolRun run_tool(const std::string& arguments) {
    const std::string out = "/tmp/qs_test_ompl_" + std::to_string(getpid()) + ".json";
    std::remove(out.c_str());
    const std::string command = std::string(QS_OMPL_TOOL) + " " + arguments + " --out " + out + " > /dev/null 2>&1";
    const int status = std::system(command.c_str());
    ToolRun r;
    REQUIRE(WIFEXITED(status));
    r.exit_code = WEXITSTATUS(status);
    std::ifstream in(out);
    if (in) r.out = nlohmann::json::parse(in, nullptr, false);
    std::remove(out.c_str());
    return r;
}

}  // namespace

TEST_CASE("qsplan_ompl plans a .qs file and reports the agreed JSON") {
    const std::string file = std::string(QS_SOURCE_DIR) + "/robots/narrow_passage.qs";
    // A wide opening keeps the runs short whatever the machine's load.
    auto model = compile_file(file, CompileOptions{{Override{"alpha", 0.4}}});
    REQUIRE(model.has_value());
    const Sequence* sequence = nullptr;
    for (const Sequence& s : model->problem.sequences)
        if (s.name == "QRRT_234") sequence = &s;
    REQUIRE(sequence != nullptr);
    nlohmann::json level_names = nlohmann::json::array();
    for (auto index : sequence->levels) level_names.push_back(model->levels[index].name);
    const Metric metric = metric_for(model->full_level());
    const double straight = distance(metric, model->problem.start.data(), model->problem.goal.data());

    for (const std::string checker : {"fcl", "native"}) {
        CAPTURE(checker);
        const ToolRun r = run_tool(file + " --planner qrrt --sequence QRRT_234 --checker " + checker +
                                   " --set alpha=0.4 --seed 5 --time 30");
        REQUIRE(r.exit_code == 0);
        const nlohmann::json& j = r.out;
        REQUIRE(j.is_object());
        CHECK(j["tool"] == "ompl");
        CHECK(j["planner"] == "QRRT");
        CHECK(j["checker"] == checker);
        CHECK(j["sequence"] == "QRRT_234");
        CHECK(j["levels"] == level_names);
        CHECK(j["seed"] == 5);
        CHECK(j["solved"] == true);
        CHECK(j["validity_checks"].get<std::uint64_t>() > 0);
        CHECK(j["nodes"].get<std::uint64_t>() >= sequence->levels.size());
        CHECK(j["peak_rss_kb"].get<long>() > 0);
        const auto& path = j["path"];
        REQUIRE(path.size() >= 2);
        CHECK(distance(metric, path.front().get<std::vector<double>>().data(), model->problem.start.data()) < 1e-12);
        CHECK(distance(metric, path.back().get<std::vector<double>>().data(), model->problem.goal.data()) < 1e-9);
        CHECK(j["path_length"].get<double>() >= straight - 1e-9);
        CHECK(j["path_length"].get<double>() <= j["raw_path_length"].get<double>() + 1e-9);
    }
    SUBCASE("RRT-Connect on the full space") {
        const ToolRun r = run_tool(file + " --planner rrtconnect --set alpha=0.4 --time 30");
        REQUIRE(r.exit_code == 0);
        CHECK(r.out["planner"] == "RRTConnect");
        CHECK(r.out["sequence"] == "trivial");
        CHECK(r.out["levels"] == nlohmann::json({model->full_level().name}));
    }
    SUBCASE("--levels runs any sequence, by level names") {
        const ToolRun r = run_tool(file + " --levels SE2,disk_link --set alpha=0.4 --seed 3 --time 30");
        REQUIRE(r.exit_code == 0);
        CHECK(r.out["sequence"] == "QRRT_34");  // the file's name for these levels
        CHECK(r.out["levels"] == nlohmann::json({"SE2", "disk_link"}));
        CHECK(r.out["nodes_per_level"].size() == 2);
        const ToolRun named = run_tool(file + " --levels R2,SE2,disk_link --set alpha=0.4 --seed 3 --time 30");
        REQUIRE(named.exit_code == 0);
        CHECK(named.out["sequence"] == "QRRT_234");
        const ToolRun rrt = run_tool(file + " --planner rrt --levels disk_link --set alpha=0.4 --time 30");
        REQUIRE(rrt.exit_code == 0);
        CHECK(rrt.out["planner"] == "RRT");
        CHECK(rrt.out["sequence"] == "QRRT_4");
        // One the file does not name is reported by its level names.
        const std::string tiny = std::string(QS_SOURCE_DIR) + "/tests/bench/tiny.qs";
        const ToolRun unnamed = run_tool(tiny + " --levels R2,arm --time 30");
        REQUIRE(unnamed.out.is_object());
        CHECK(unnamed.out["sequence"] == "R2,arm");
        CHECK(unnamed.out["levels"] == nlohmann::json({"R2", "arm"}));
    }
    SUBCASE("--levels that OMPL cannot plan are bad input") {
        for (const std::string bad : {" --levels R2,bogus,disk_link", " --levels R2,SE2", " --levels SE2,R2,disk_link",
                                      " --planner rrt --levels R2,disk_link"}) {
            CAPTURE(bad);
            const ToolRun r = run_tool(file + bad);
            CHECK(r.exit_code == 2);
            REQUIRE(r.out.is_object());
            CHECK(r.out.contains("error"));
        }
        // Contradictory options: refused before any output file is named.
        CHECK(run_tool(file + " --levels R2,disk_link --sequence QRRT_24").exit_code == 2);
        CHECK(run_tool(file + " --levels R2,bogus,disk_link").out["error"].get<std::string>().find("bogus") != std::string::npos);
    }
    SUBCASE("--independent-vertex-rngs changes QRRT's vertex draws, not the problem") {
        const std::string run = file + " --levels R2,SE2,disk_link --set alpha=0.4 --seed 4 --time 30";
        const ToolRun a = run_tool(run), b = run_tool(run), c = run_tool(run + " --independent-vertex-rngs");
        REQUIRE(a.exit_code == 0);
        REQUIRE(c.exit_code == 0);
        CHECK(a.out["nodes_per_level"] == b.out["nodes_per_level"]);  // OMPL's runs repeat
        CHECK(c.out["levels"] == a.out["levels"]);
        CHECK(c.out["nodes_per_level"] != a.out["nodes_per_level"]);
    }
    SUBCASE("--iterations and --no-simplify") {
        // Closed opening: nothing is solved, the run ends at the iteration limit, long before the time.
        const ToolRun r = run_tool(file + " --planner rrt --set alpha=0.05 --iterations 500 --no-simplify --time 30");
        CHECK(r.exit_code == 1);
        CHECK(r.out["solved"] == false);
        CHECK(r.out["time_s"].get<double>() < 25);
        const ToolRun s = run_tool(file + " --planner rrt --set alpha=0.4 --no-simplify --time 30");
        REQUIRE(s.exit_code == 0);
        CHECK(s.out["path_length"] == s.out["raw_path_length"]);
        CHECK(s.out["simplify_s"] == 0);
    }
    SUBCASE("bad input exits 2 and says why") {
        const ToolRun r = run_tool(file + " --planner qrrt --sequence no_such_sequence");
        CHECK(r.exit_code == 2);
        REQUIRE(r.out.is_object());
        CHECK(r.out["error"].get<std::string>().find("no_such_sequence") != std::string::npos);
        CHECK(run_tool(file + " --planner bogus").exit_code == 2);
    }
    SUBCASE("the memory probe grows a tree to the asked size") {
        const ToolRun r = run_tool(file + " --planner rrt --memory-probe 300 --time 30");
        REQUIRE(r.exit_code == 0);
        const auto& probe = r.out["memory_probe"];
        CHECK(probe["nodes"].get<std::uint64_t>() >= 300);
        CHECK(probe["nodes"].get<std::uint64_t>() < 310);
#ifndef __SANITIZE_ADDRESS__  // ASan's allocator bypasses glibc's, so mallinfo2 sees nothing
        CHECK(probe["heap_bytes_per_node"].get<double>() > 0);
#endif
    }
}
#endif
