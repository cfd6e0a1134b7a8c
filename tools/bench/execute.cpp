#include "tools/bench/execute.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "engine/collision/collision.hpp"
#include "engine/collision/certified_checker.hpp"
#include "engine/collision/clearance.hpp"
#include "engine/collision/fcl_checker.hpp"
#include "engine/planner/certify.hpp"
#include "engine/planner/motion.hpp"
#include "engine/planner/portfolio.hpp"
#include "engine/planner/qrrt.hpp"
#include "tools/common/path_json.hpp"

extern char** environ;

namespace qs::bench {

struct Executor::Worker {
    int point = -1;
    std::unique_ptr<NativeChecker> native;
    std::unique_ptr<FclChecker> fcl;
    std::unique_ptr<CertifiedChecker> fine;  // over *fcl
    std::unique_ptr<NativeClearance> clearance;
    // A portfolio run's threads beyond the first (--threads): checkers of their own.
    std::vector<std::unique_ptr<NativeChecker>> more_native;
    std::vector<std::unique_ptr<FclChecker>> more_fcl;
    std::vector<std::unique_ptr<CertifiedChecker>> more_fine;  // over more_fcl (a certified checker copies the model)
    std::vector<std::unique_ptr<NativeClearance>> more_clearance;
};

// Succeeds when the path in the result file `file` joins start and goal collision-free at the fine
// resolution (what `qsplan verify` checks); else the error says what is wrong with it.
Expected<void, std::string> verify_path(const Model& model, const std::string& file) {
    const auto path = cli::load_path_json(file, model);
    if (!path) return fail(path.error());
    const Level& full = model.full_level();
    const Metric m = metric_for(full);
    FclChecker fcl(model);
    const SweepBound sweep = sweep_bound(model, full);
    const auto f = check_path(fcl, m, model.levels.size() - 1, *path, model.problem.start.data(), model.problem.goal.data(),
                              EdgeResolution(edge_step(m, fine_resolution(model.problem.settings.resolution)), sweep,
                                             fine_move(model)));
    if (!f) return {};
    switch (f->kind) {
        case PathFault::Kind::Empty: return fail(std::string("the path is empty"));
        case PathFault::Kind::WrongStart: return fail(std::string("the path does not start at the start"));
        case PathFault::Kind::WrongGoal: return fail(std::string("the path does not end at the goal"));
        case PathFault::Kind::FirstState: return fail(std::string("the path's first state is in collision"));
        case PathFault::Kind::Segment: break;
    }
    const auto c = fcl.find_contact(model.levels.size() - 1, f->config.data());
    return fail("segment " + std::to_string(f->segment) + " collides at state " + std::to_string(f->state) + " of " +
           std::to_string(f->states) + (c ? ": " + describe(model, *c) : std::string()));
}

// Whether the path in the result file passes the certificate `qsplan verify` gives (every edge
// proven to keep the problem's clearance, engine/planner/certify.hpp). The file was read above.
bool certified_path(const Model& model, const std::string& file) {
    const auto path = cli::load_path_json(file, model);
    if (!path) return false;
    const Metric m = metric_for(model.full_level());
    NativeClearance clearance(model);
    EdgeCertifier<NativeClearance> cert(model, m, model.levels.size() - 1,
                                        report_limits(model, model.problem.settings.clearance, 0.1));
    return certify_path(cert, clearance, m.stride(), *path).certified;
}

std::string ompl_levels(const BenchSequence& seq, const std::string& planner) {
    if (seq.portfolio() || (planner != "qrrt" && !seq.trivial())) return "";
    std::string names;
    for (const std::string& n : seq.level_names) names += (names.empty() ? "" : ",") + n;
    return names;
}

RunRecord start_record(const BenchPoint& point, const RunSpec& spec, const std::string& ompl_planner) {
    const BenchSequence& seq = point.sequences[spec.sequence];
    RunRecord r;
    r.index = spec.index;
    r.tool = to_string(spec.tool);
    if (spec.tool == Tool::Qsplan) r.planner = "QRRT";
    else r.planner = ompl_planner == "rrt" ? "RRT" : ompl_planner == "rrtconnect" ? "RRTConnect" : "QRRT";
    r.assignment = point.assignment.label;
    for (const Override& o : point.assignment.values) r.sweep.emplace_back(o.name, o.value);
    r.sequence = seq.name;
    r.levels = seq.level_names;
    r.dims = seq.dims;
    r.dof = point.model.full_level().dimension;
    r.run = spec.run;
    r.seed = spec.seed;
    r.time_limit_s = point.settings.time_limit;
    r.iteration_limit = point.settings.iteration_limit;
    return r;
}

Executor::Executor(const std::vector<BenchPoint>& points, ExecOptions options, unsigned workers, const std::atomic<bool>& stop)
    : points_(points), options_(std::move(options)), stop_(stop) {
    for (unsigned i = 0; i < std::max(1u, workers); ++i) workers_.push_back(std::make_unique<Worker>());
}

Executor::~Executor() = default;

std::optional<RunRecord> Executor::operator()(const RunSpec& spec, unsigned worker) {
    if (spec.tool == Tool::Ompl) return run_ompl(spec);
    return run_qsplan(spec, *workers_[worker % workers_.size()]);
}

std::optional<RunRecord> Executor::run_qsplan(const RunSpec& spec, Worker& w) {
    const BenchPoint& p = points_[spec.assignment];
    if (w.point != static_cast<int>(spec.assignment)) {
        // Runs come in sweep-point order, so a worker rebuilds its checkers about once per point.
        w.native = std::make_unique<NativeChecker>(p.model);
        w.fcl = std::make_unique<FclChecker>(p.model);
        // (Not with --checker fcl, which re-checks with FCL itself.)
        w.fine = options_.fcl_planning ? nullptr : std::make_unique<CertifiedChecker>(p.model, *w.fcl);
        w.clearance = std::make_unique<NativeClearance>(p.model);
        w.more_fine.clear();
        w.more_native.clear();
        w.more_fcl.clear();
        w.more_clearance.clear();
        for (unsigned t = 1; t < options_.threads; ++t) {
            w.more_native.push_back(std::make_unique<NativeChecker>(p.model));
            w.more_fcl.push_back(std::make_unique<FclChecker>(p.model));
            w.more_fine.push_back(options_.fcl_planning ? nullptr : std::make_unique<CertifiedChecker>(p.model, *w.more_fcl.back()));
            w.more_clearance.push_back(std::make_unique<NativeClearance>(p.model));
        }
        w.point = static_cast<int>(spec.assignment);
    }
    Settings settings = p.settings;
    settings.seed = spec.seed;
    const BenchSequence& bs = p.sequences[spec.sequence];
    const PlanJob job = [&](unsigned t, const Sequence& seq, const Settings& s, const std::atomic<bool>* stop, std::atomic<bool>* solved) {
        NativeChecker& native = t == 0 ? *w.native : *w.more_native[t - 1];
        FclChecker& fcl = t == 0 ? *w.fcl : *w.more_fcl[t - 1];
        NativeClearance& clearance = t == 0 ? *w.clearance : *w.more_clearance[t - 1];
        if (options_.fcl_planning) return plan_qrrt(p.model, seq, s, fcl, fcl, clearance, stop, solved);
        return plan_qrrt(p.model, seq, s, native, t == 0 ? *w.fine : *w.more_fine[t - 1], clearance, stop, solved);
    };
    // `auto`, restarts or threads go through the portfolio; a plain run stays one QRRT run.
    const bool restarts = settings.restart == RestartKind::Luby;
    std::string solved_by;
    std::uint64_t restart = 0;
    PlanResult res;
    if (bs.portfolio() || restarts || options_.threads > 1) {
        if (bs.portfolio() && settings.restart == RestartKind::Unset) {
            settings.restart = RestartKind::Luby;
            settings.restart_unit = kAutoRestartUnit;
        }
        const std::vector<Sequence> one = {bs.as_sequence()};
        const std::vector<Sequence>& cands = bs.portfolio() ? bs.candidates : one;
        PortfolioResult pr = plan_portfolio(cands, settings, options_.threads, job, &stop_);
        solved_by = cands[pr.candidate].name;
        restart = pr.restart;
        res = std::move(pr.plan);
    } else {
        res = job(0, bs.as_sequence(), settings, &stop_, nullptr);
    }
    if (res.stop == StopReason::Interrupted) return std::nullopt;
    RunRecord r = start_record(p, spec, options_.ompl_planner);
    r.solved = res.solved;
    r.stop = to_string(res.stop);
    // The solve: neither shortcutting nor the returned path's certificate report counts.
    r.time_s = std::max(0.0, res.time_s - res.simplify_time_s - res.certificate_time_s);
    r.simplify_time_s = res.simplify_time_s;
    r.recheck_time_s = res.recheck_time_s;
    r.iterations = res.iterations;
    // Solve checks, as OMPL's validity_checks and as time_s: shortcutting's are apart.
    r.collision_checks = res.collision_checks - res.simplify_checks;
    r.simplify_checks = res.simplify_checks;
    for (const LevelReport& l : res.levels) r.nodes.push_back(l.nodes);
    r.path_length = res.solved ? res.path_length : 0.0;
    r.waypoints = res.solved ? res.waypoints() : 0;
    if (res.solved && !solved_by.empty()) {
        r.solved_by = solved_by;
        r.restart = restart;
    }
    return r;
}

std::optional<RunRecord> Executor::run_ompl(const RunSpec& spec) {
    const BenchPoint& p = points_[spec.assignment];
    RunRecord r = start_record(p, spec, options_.ompl_planner);
    const std::string out = options_.scratch_dir + "/ompl-" + std::to_string(spec.index) + ".json";
    // The same problem and limits as the qsplan run: every setting the bench overrides is passed on.
    std::vector<std::string> args = {options_.ompl_bin, options_.file, "--planner", options_.ompl_planner,
                                     "--levels", ompl_levels(p.sequences[spec.sequence], options_.ompl_planner),
                                     "--seed", std::to_string(spec.seed), "--time", format_number(p.settings.time_limit),
                                     "--iterations", std::to_string(p.settings.iteration_limit), "--out", out};
    if (!p.settings.simplify) args.push_back("--no-simplify");
    for (const Override& o : options_.sets) args.insert(args.end(), {"--set", o.name + "=" + format_number(o.value)});
    for (const Override& o : p.assignment.values) args.insert(args.end(), {"--set", o.name + "=" + format_number(o.value)});
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    std::remove(out.c_str());

    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    const std::string err = options_.scratch_dir + "/ompl-" + std::to_string(spec.index) + ".err";
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    pid_t pid = -1;
    const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) {
        r.stop = "error";
        r.error = "cannot start " + options_.ompl_bin;
        return r;
    }
    // A child that overruns its limit by far is killed, so one hung run cannot stall the bench.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(p.settings.time_limit * 2 + 30);
    int status = 0;
    bool killed = false;
    for (;;) {
        const pid_t w = waitpid(pid, &status, WNOHANG);
        if (w == pid) break;
        if (w < 0 && errno != EINTR) break;
        if (stop_.load() || std::chrono::steady_clock::now() > deadline) {
            kill(pid, stop_.load() ? SIGTERM : SIGKILL);
            waitpid(pid, &status, 0);
            killed = true;
            break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    // The child's last words on stderr say why a run failed.
    std::string last_error;
    {
        std::ifstream e(err);
        for (std::string line; std::getline(e, line);)
            if (!line.empty()) last_error = line;
    }
    std::remove(err.c_str());
    if (stop_.load()) {
        std::remove(out.c_str());
        return std::nullopt;
    }
    std::ifstream in(out);
    std::stringstream ss;
    ss << in.rdbuf();
    const auto j = nlohmann::json::parse(ss.str(), nullptr, false);
    // OMPL checks edges at the problem's resolution only; qsplan's own paths pass a re-check at ten
    // times finer (the planner's final validation), so an OMPL path must too before it counts.
    std::string fault;
    int certified = -1;
    if (!killed && j.is_object() && !j.contains("error") && j.value("solved", false)) {
        if (auto ok = verify_path(p.model, out); !ok) fault = ok.error();
        else certified = certified_path(p.model, out) ? 1 : 0;
    }
    std::remove(out.c_str());
    if (killed || j.is_discarded() || !j.is_object() || j.contains("error")) {
        r.stop = "error";
        r.error = killed ? "qsplan_ompl overran its time limit and was killed"
                 : (j.is_object() && j.contains("error") && j["error"].is_string()) ? j["error"].get<std::string>()
                 : !last_error.empty() ? last_error
                 : "qsplan_ompl wrote no result (exit status " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")";
        return r;
    }
    r.solved = j.value("solved", false) && fault.empty();
    r.stop = r.solved ? "solved" : fault.empty() ? "time" : "invalid_path";
    r.path_fault = fault;
    r.certified = certified;
    r.time_s = j.value("time_s", 0.0);
    r.simplify_time_s = j.value("simplify_s", 0.0);
    r.collision_checks = j.value("validity_checks", std::uint64_t{0});
    r.simplify_checks = j.value("simplify_checks", std::uint64_t{0});
    if (j.contains("nodes_per_level") && j["nodes_per_level"].is_array())
        for (const auto& n : j["nodes_per_level"])
            if (n.is_number_unsigned()) r.nodes.push_back(n.get<std::uint64_t>());
    r.path_length = r.solved ? j.value("path_length", 0.0) : 0.0;
    if (r.solved && j.contains("path") && j["path"].is_array()) r.waypoints = j["path"].size();
    return r;
}

}  // namespace qs::bench
