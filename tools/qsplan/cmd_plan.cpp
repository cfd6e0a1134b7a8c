// qsplan FILE.qs [--out PATH.json] [--trees TREES.json [--trees-max N]] [--seed N] [--time S]
//                [--iterations N] [--sequence NAME|auto] [--checker native|fcl] [--fiber-base vertex|edge]
//                [--extend whole|partial] [--motion certified|resolution] [--clearance D]
//                [--no-simplify] [--set NAME=VALUE]...
//                [--restart none|luby:UNIT] [--threads N] [--range-scope level|full]
//                [--resolution-scope level|full]
// With restarts, `--sequence auto` or more than one thread the run goes through the portfolio
// (engine/planner/portfolio.hpp); otherwise it is one plain QRRT run, as before either existed.
// Compiles the file, checks start and goal, plans with QRRT, prints a summary and writes the
// result as JSON (whole or not at all), and with --trees each level's tree (tools/common/trees_json.hpp),
// solved or not: an unsolved run's trees show where it got stuck. Exit 0 solved, 1 not solved within the limits, 2 bad
// input, 130 interrupted (SIGINT/SIGTERM; no output file then).
#include <atomic>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dsl/frontend.hpp"
#include "tools/common/atomic_file.hpp"
#include "engine/collision/clearance.hpp"
#include "tools/common/cli_args.hpp"
#include "tools/common/tree_sample.hpp"
#include "tools/common/trees_json.hpp"
#include "engine/collision/collision.hpp"
#include "engine/collision/certified_checker.hpp"
#include "engine/collision/fcl_checker.hpp"
#include "engine/core/setting_names.hpp"
#include "engine/planner/portfolio.hpp"
#include "engine/planner/qrrt.hpp"
#include "engine/planner/sequences.hpp"
#include "engine/core/space.hpp"
#include "tools/qsplan/commands.hpp"
#include "tools/qsplan/endpoints.hpp"
#include "tools/qsplan/interrupt.hpp"

namespace qs::cli {

namespace {

constexpr const char* kUsage =
    "usage: qsplan FILE.qs [--out PATH.json] [--trees TREES.json [--trees-max N]] [--seed N]\n"
    "                      [--time SECONDS] [--iterations N]\n"
    "                      [--sequence NAME|auto] [--checker native|fcl] [--fiber-base vertex|edge]\n"
    "                      [--extend whole|partial] [--motion certified|resolution] [--clearance D]\n"
    "                      [--no-simplify] [--set NAME=VALUE]...\n"
    "                      [--restart none|luby:UNIT] [--threads N] [--range-scope level|full]\n"
    "                      [--resolution-scope level|full]\n";

int usage_error(const std::string& message) { return cmdline::usage_error("qsplan", message, kUsage); }

// Beyond a million nodes per level a trees file runs to tens of megabytes, more than a browser
// draws smoothly; a bound that still lets a user write a whole large tree.
constexpr std::uint64_t kMaxTreesMax = 1000000;

struct PlanArgs {
    std::string file, out, trees, sequence, checker = "native";
    std::optional<std::uint64_t> seed, iterations, trees_max;
    std::optional<double> time;
    std::optional<FiberBase> fiber_base;
    std::optional<Extend> extend;
    std::optional<Motion> motion;
    std::optional<double> clearance;
    std::optional<RestartSpec> restart;
    std::optional<Scope> range_scope, resolution_scope;
    unsigned threads = 1;
    bool no_simplify = false;
    std::vector<Override> overrides;
};

Expected<void, std::string> parse_args(Args args, PlanArgs& a) {
    using cmdline::parse_number;
    cmdline::Reader in(args);
    while (!in.done()) {
        const std::string_view arg = in.next();
        if (arg == "--out" || arg == "--seed" || arg == "--time" || arg == "--iterations" || arg == "--sequence" ||
            arg == "--checker" || arg == "--fiber-base" || arg == "--extend" || arg == "--motion" ||
            arg == "--clearance" || arg == "--set" || arg == "--trees" || arg == "--trees-max" || arg == "--restart" ||
            arg == "--threads" || arg == "--range-scope" || arg == "--resolution-scope") {
            const auto v = in.value();
            if (!v) return fail(std::string(arg) + " needs a value");
            if (arg == "--out") {
                a.out = std::string(*v);
            } else if (arg == "--trees") {
                a.trees = std::string(*v);
            } else if (arg == "--trees-max") {
                a.trees_max = parse_number<std::uint64_t>(*v);
                if (!a.trees_max || *a.trees_max == 0 || *a.trees_max > kMaxTreesMax)
                    return fail("--trees-max takes a whole number of nodes per level from 1 to " +
                                std::to_string(kMaxTreesMax) + ", not '" + std::string(*v) + "'");
            } else if (arg == "--seed") {
                a.seed = parse_number<std::uint64_t>(*v);
                if (!a.seed) return fail("--seed takes a non-negative integer, not '" + std::string(*v) + "'");
            } else if (arg == "--iterations") {
                a.iterations = parse_number<std::uint64_t>(*v);
                if (!a.iterations) return fail("--iterations takes a non-negative integer, not '" + std::string(*v) + "'");
            } else if (arg == "--time") {
                a.time = parse_number<double>(*v);
                if (!a.time || !std::isfinite(*a.time) || *a.time <= 0)
                    return fail("--time takes a positive number of seconds, not '" + std::string(*v) + "'");
            } else if (arg == "--sequence") {
                a.sequence = std::string(*v);
            } else if (arg == "--checker") {
                if (*v != "native" && *v != "fcl") return fail("--checker is native or fcl, not '" + std::string(*v) + "'");
                a.checker = std::string(*v);
            } else if (arg == "--fiber-base") {
                a.fiber_base = parse_fiber_base(*v);
                if (!a.fiber_base) return fail("--fiber-base is vertex or edge, not '" + std::string(*v) + "'");
            } else if (arg == "--extend") {
                a.extend = parse_extend(*v);
                if (!a.extend) return fail("--extend is whole or partial, not '" + std::string(*v) + "'");
            } else if (arg == "--motion") {
                a.motion = parse_motion(*v);
                if (!a.motion) return fail("--motion is certified or resolution, not '" + std::string(*v) + "'");
            } else if (arg == "--clearance") {
                a.clearance = parse_number<double>(*v);
                if (!a.clearance || !std::isfinite(*a.clearance) || *a.clearance < 0)
                    return fail("--clearance takes a distance of 0 or more (model units), not '" + std::string(*v) + "'");
            } else if (arg == "--restart") {
                a.restart = parse_restart(*v);
                if (!a.restart)
                    return fail("--restart is none or luby:UNIT with UNIT a positive number of iterations (e.g. luby:1000), not '" +
                                std::string(*v) + "'");
            } else if (arg == "--threads") {
                const auto n = parse_number<unsigned>(*v);
                if (!n || *n < 1 || *n > 256) return fail("--threads takes a whole number from 1 to 256, not '" + std::string(*v) + "'");
                a.threads = *n;
            } else if (arg == "--range-scope" || arg == "--resolution-scope") {
                const auto sc = parse_scope(*v);
                if (!sc) return fail(std::string(arg) + " is level or full, not '" + std::string(*v) + "'");
                (arg == "--range-scope" ? a.range_scope : a.resolution_scope) = sc;
            } else {
                auto o = parse_override(*v);
                if (!o) return fail("--set " + std::string(*v) + ": " + o.error());
                a.overrides.push_back(*o);
            }
        } else if (arg == "--no-simplify") {
            a.no_simplify = true;
        } else if (cmdline::is_option(arg)) {
            return fail("unknown option '" + std::string(arg) + "'");
        } else if (a.file.empty()) {
            a.file = std::string(arg);
        } else {
            return fail("more than one input file ('" + a.file + "', '" + std::string(arg) + "')");
        }
    }
    if (a.file.empty()) return fail(std::string("no input file"));
    if (a.trees_max && a.trees.empty()) return fail(std::string("--trees-max goes with --trees FILE.json"));
    return {};
}

std::string fmt(const char* f, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, f, v);
    return buf;
}

std::string sequence_text(const Model& m, const Sequence& s) {
    std::string t;
    for (const auto i : s.levels) t += (t.empty() ? "" : " ") + m.levels[i].name;
    return t;
}

// The start or goal in collision, located at its statement (tools/qsplan/endpoints.hpp).
template <class Checker>
std::optional<std::string> endpoint_error(const Model& m, Checker& checker, const char* what, const std::vector<double>& q) {
    const std::size_t full = m.levels.size() - 1;
    if (auto c = checker.find_contact(full, q.data())) return endpoint_collision(m, what, *c);
    return std::nullopt;
}

// The returned path's certificate (Motion::Certified), else null.
nlohmann::json certificate_json(const Model& m, const PlanResult& r) {
    if (r.motion != Motion::Certified || !r.solved) return nullptr;
    const Level& full = m.full_level();
    std::string where;
    if (r.proven_body >= 0) where = m.bodies.name[full.body_begin + static_cast<std::size_t>(r.proven_body)] + " and obstacles";
    else if (r.proven_pair >= 0) {
        const std::size_t p = full.pair_begin + static_cast<std::size_t>(r.proven_pair);
        where = m.bodies.name[m.self_pairs.a[p]] + " and " + m.bodies.name[m.self_pairs.b[p]];
    }
    return {{"proven_clearance", r.proven_clearance}, {"edge", r.proven_edge}, {"t", r.proven_t}, {"between", where},
            {"certified_edges", r.certified_edges}, {"clearance_queries", r.certify_states},
            {"time_s", r.certificate_time_s}};
}

// What a portfolio run adds to the result: its candidates, schedule and which job solved.
struct PortfolioInfo {
    bool used = false;
    std::vector<Sequence> candidates;
    unsigned threads = 1;
    PortfolioResult result;
};

std::string result_json(const Model& m, const Sequence& seq, const Settings& st, const PlanArgs& a, const PlanResult& r,
                        const PortfolioInfo& pf) {
    using nlohmann::json;
    json levels = json::array();
    for (const auto& l : r.levels) levels.push_back({{"name", l.name}, {"dimension", l.dimension}, {"nodes", l.nodes}});
    json names = json::array();
    for (const auto i : seq.levels) names.push_back(m.levels[i].name);
    json overrides = json::array();
    for (const auto& o : a.overrides) overrides.push_back({{"name", o.name}, {"value", o.value}});
    // One field per line and one configuration per line: readable, and diffs stay small.
    const std::pair<const char*, json> fields[] = {
        {"solved", r.solved},
        {"stop", to_string(r.stop)},
        {"file", a.file},
        {"sequence", {{"name", seq.name}, {"levels", names}}},
        {"time_s", r.time_s},
        {"simplify_time_s", r.simplify_time_s},
        {"recheck_time_s", r.recheck_time_s},
        {"iterations", r.iterations},
        {"seed", st.seed},
        {"checker", a.checker},
        {"fiber_base", to_string(st.fiber_base)},
        {"extend", to_string(st.extend)},
        {"resolution", st.resolution},
        {"motion", to_string(r.motion)},
        {"clearance", st.clearance},
        {"certificate", certificate_json(m, r)},
        {"overrides", overrides},
        {"levels", levels},
        {"collision_checks", r.collision_checks},
        {"simplify_checks", r.simplify_checks},
        {"rejected_paths", r.rejected_paths},
        {"shortcuts", r.shortcuts},
        {"bytes_per_node", r.bytes_per_node},
        {"path_length_raw", r.path_length_raw},
        {"path_length", r.path_length},
    };
    std::string out = "{\n";
    for (const auto& [k, v] : fields) out += "  \"" + std::string(k) + "\": " + v.dump() + ",\n";
    if (pf.used) {
        // Only for portfolio runs, so that other results read as before. `sequence` above is the
        // candidate that solved (the last one tried when none did); restart and run_seed replay it.
        json cands = json::array();
        for (const Sequence& c : pf.candidates) cands.push_back(c.name);
        const std::pair<const char*, json> more[] = {
            {"restart", pf.result.restart},
            {"run_seed", pf.result.run_seed},
            {"restart_policy", st.restart == RestartKind::Luby ? restart_text(st.restart, st.restart_unit) : std::string("none")},
            {"candidates", cands},
            {"threads", pf.threads},
            {"jobs", pf.result.jobs},
            // Threads: from the winner's stop flag to the last other job's end.
            {"stop_latency_s", pf.result.stop_latency_s},
        };
        for (const auto& [k, v] : more) out += "  \"" + std::string(k) + "\": " + v.dump() + ",\n";
    }
    out += "  \"path\": [";
    for (std::size_t w = 0; w < r.waypoints(); ++w) {
        json q = json::array();
        for (std::size_t c = 0; c < r.stride; ++c) q.push_back(r.path[w * r.stride + c]);
        out += (w ? ",\n    " : "\n    ") + q.dump();
    }
    out += r.waypoints() ? "\n  ]\n}\n" : "]\n}\n";
    return out;
}

void print_summary(const Model& m, const Sequence& seq, const Settings& st, const PlanResult& r) {
    if (r.solved) {
        std::printf("solved in %.4f s, %llu iterations, sequence %s (%s)\n", r.time_s,
                    static_cast<unsigned long long>(r.iterations), seq.name.c_str(), sequence_text(m, seq).c_str());
    } else {
        const std::string why = r.stop == StopReason::IterationLimit
                                    ? "iteration limit " + std::to_string(st.iteration_limit) + " reached"
                                    : "time limit " + fmt("%g", st.time_limit) + " s reached";
        std::printf("not solved: %s after %.4f s, %llu iterations, sequence %s (%s)\n", why.c_str(), r.time_s,
                    static_cast<unsigned long long>(r.iterations), seq.name.c_str(), sequence_text(m, seq).c_str());
    }
    for (const auto& l : r.levels)
        std::printf("  %-12s %-14s %8llu nodes%s\n", l.name.c_str(), space_name(m.levels[l.level]).c_str(),
                    static_cast<unsigned long long>(l.nodes), l.connected ? "  (path)" : "");
    std::printf("  collision checks %llu", static_cast<unsigned long long>(r.collision_checks));
    if (r.rejected_paths) std::printf(", %u tree paths rejected at resolution/10", r.rejected_paths);
    std::printf("\n");
    if (r.solved) {
        std::printf("  path length %.4f", r.path_length_raw);
        if (st.simplify) std::printf(" -> %.4f after %u shortcuts (%.4f s)", r.path_length, r.shortcuts, r.simplify_time_s);
        std::printf(", %zu waypoints\n", r.waypoints());
        if (r.motion == Motion::Certified)
            std::printf("  certified: every edge keeps at least %.6g (proven %.6g at edge %zu, t %.3f)\n",
                        r.required_clearance, r.proven_clearance, r.proven_edge, r.proven_t);
        if (r.shortcut_rejected)
            std::printf("  note: the fine check refused the first shortcut path; %s\n",
                        r.shortcuts ? "shortcut again under its rule" : "the tree path is kept");
    }
}

}  // namespace

int plan(Args args) {
    PlanArgs a;
    if (auto ok = parse_args(args, a); !ok) return usage_error(ok.error());

    // Installed first: a signal during compilation still ends the run with 130 and no file.
    const std::atomic<bool>& g_stop = install_interrupt_handlers();
    CompileOptions options;
    options.overrides = a.overrides;
    Diagnostics warnings;
    options.warnings = &warnings;
    auto compiled = compile_file(a.file, options);
    if (!compiled) {
        std::fputs(render(compiled.error()).c_str(), stderr);
        return 2;
    }
    std::fputs(render(warnings).c_str(), stderr);
    const Model& model = *compiled;
    Settings st = model.problem.settings;
    if (a.seed) st.seed = *a.seed;
    if (a.time) st.time_limit = *a.time;
    if (a.iterations) st.iteration_limit = *a.iterations;
    if (a.no_simplify) st.simplify = false;
    if (a.fiber_base) st.fiber_base = *a.fiber_base;
    if (a.extend) st.extend = *a.extend;
    if (a.motion) st.motion = *a.motion;
    if (a.clearance) st.clearance = *a.clearance;
    if (st.motion == Motion::Resolution && st.clearance > 0) {
        std::fprintf(stderr, "qsplan: a clearance (%g) needs --motion certified: states checked a resolution apart prove "
                             "no distance\n", st.clearance);
        return 2;
    }

    if (a.restart) {
        st.restart = a.restart->kind;
        st.restart_unit = a.restart->unit;
    }
    if (a.range_scope) st.range_scope = *a.range_scope;
    if (a.resolution_scope) st.resolution_scope = *a.resolution_scope;

    if (model.problem.sequences.empty()) {
        std::fprintf(stderr, "qsplan: %s has no sequence to plan with\n", a.file.c_str());
        return 2;
    }
    PortfolioInfo pf;
    pf.threads = a.threads;
    const bool use_auto = a.sequence == "auto" || (a.sequence.empty() && model.problem.auto_sequence);
    const Sequence* seq = &model.problem.sequences.front();
    if (use_auto) {
        pf.candidates = auto_candidates(model);
        if (st.restart == RestartKind::Unset) {
            st.restart = RestartKind::Luby;
            st.restart_unit = kAutoRestartUnit;
        }
        if (st.restart == RestartKind::None && a.threads <= 1) {
            std::fprintf(stderr, "qsplan: --sequence auto on one thread interleaves its candidates by restarts, and "
                                 "--restart none leaves it none: give --restart luby:UNIT or --threads N\n");
            return 2;
        }
    } else if (!a.sequence.empty()) {
        seq = nullptr;
        for (const auto& s : model.problem.sequences)
            if (s.name == a.sequence) seq = &s;
        if (!seq) {
            std::string known;
            for (const auto& s : model.problem.sequences) known += "\n  " + s.name + " = " + sequence_text(model, s);
            std::fprintf(stderr, "qsplan: %s has no sequence '%s'; its sequences are:%s\n  auto = the portfolio of them\n",
                         a.file.c_str(), a.sequence.c_str(), known.c_str());
            return 2;
        }
    }
    if (!use_auto) pf.candidates = {*seq};
    for (const Sequence& c : pf.candidates)
        if (auto ok = check_sequence(model, c); !ok) {
            std::fprintf(stderr, "qsplan: %s: %s\n", a.file.c_str(), ok.error().c_str());
            return 2;
        }
    pf.used = use_auto || st.restart == RestartKind::Luby || a.threads > 1;

    NativeChecker native(model);
    FclChecker fcl(model);
    // Both checkers must agree that the ends are free: `qsplan verify` checks the start with FCL.
    for (const auto& [what, q] : {std::pair<const char*, const std::vector<double>*>{"start", &model.problem.start},
                                  {"goal", &model.problem.goal}}) {
        auto err = a.checker == "native" ? endpoint_error(model, native, what, *q) : std::nullopt;
        if (!err) err = endpoint_error(model, fcl, what, *q);
        if (err) {
            std::fputs(err->c_str(), stderr);
            return 2;
        }
    }

    NativeClearance clearance(model);
    if (st.motion == Motion::Certified) {
        const double required = st.clearance + certify_limits(model, st.clearance).floor;
        for (const auto& [what, q] : {std::pair<const char*, const std::vector<double>*>{"start", &model.problem.start},
                                      {"goal", &model.problem.goal}})
            if (auto err = endpoint_too_close(model, clearance, what, *q, required)) {
                std::fputs(err->c_str(), stderr);
                return 2;
            }
    }

    // Certified planning proves every returned edge with the native clearance query; at
    // resolution, native planning re-checks its paths with FCL's verdicts, certified natively
    // where it can (engine/collision/certified_checker.hpp). --checker fcl checks states with FCL
    // throughout. With --trees, each level's tree is drawn (sampled, at its points in the world)
    // before the planner frees it.
    std::vector<TreeDrawing> trees;
    const std::size_t trees_max = a.trees_max ? static_cast<std::size_t>(*a.trees_max) : kDefaultTreeNodes;
    const auto keep_tree = [&](std::uint16_t level, const TreeView& view) {
        trees.push_back(draw_tree(model, level, view, trees_max));
    };
    const auto run = [&](auto& checker, auto& fine) {
        if (a.trees.empty()) return plan_qrrt(model, *seq, st, checker, fine, clearance, &g_stop);
        return plan_qrrt_trees(model, *seq, st, checker, fine, clearance, &g_stop, keep_tree);
    };
    const PlanResult r = [&] {
        if (pf.used) {
            // One set of checkers per thread over the shared, read-only model; thread 0 takes the ones above.
            // Made once, not per job: a certified checker copies and grows the model.
            struct Checkers {
                std::unique_ptr<NativeChecker> native;
                std::unique_ptr<FclChecker> fcl;
                std::unique_ptr<CertifiedChecker> fine;
                std::unique_ptr<NativeClearance> clearance;
            };
            std::vector<Checkers> sets(a.threads);
            for (unsigned w = 0; w < a.threads; ++w) {
                if (w > 0)
                    sets[w] = {std::make_unique<NativeChecker>(model), std::make_unique<FclChecker>(model), nullptr,
                               std::make_unique<NativeClearance>(model)};
                if (a.checker != "fcl") sets[w].fine = std::make_unique<CertifiedChecker>(model, w == 0 ? fcl : *sets[w].fcl);
            }
            const PlanJob job = [&](unsigned w, const Sequence& sq, const Settings& js, const std::atomic<bool>* stop, std::atomic<bool>* solved) {
                NativeChecker& nat = w == 0 ? native : *sets[w].native;
                FclChecker& f = w == 0 ? fcl : *sets[w].fcl;
                NativeClearance& c = w == 0 ? clearance : *sets[w].clearance;
                if (a.checker == "fcl") return plan_qrrt(model, sq, js, f, f, c, stop, solved);
                return plan_qrrt(model, sq, js, nat, *sets[w].fine, c, stop, solved);
            };
            pf.result = plan_portfolio(pf.candidates, st, a.threads, job, &g_stop);
            seq = &pf.candidates[pf.result.candidate];
            return pf.result.plan;
        }
        if (a.checker == "fcl") return run(fcl, fcl);
        CertifiedChecker fine(model, fcl);
        return run(native, fine);
    }();
    if (r.stop == StopReason::Interrupted || g_stop.load()) {
        std::fprintf(stderr, "qsplan: interrupted after %.3f s, %llu iterations; no output written\n", r.time_s,
                     static_cast<unsigned long long>(r.iterations));
        return 130;
    }
    print_summary(model, *seq, st, r);
    if (pf.used)
        std::printf("  portfolio: %zu candidate%s, restart %s, %u thread%s; restart %llu (seed %llu) solved after %llu jobs\n",
                    pf.candidates.size(), pf.candidates.size() == 1 ? "" : "s",
                    st.restart == RestartKind::Luby ? restart_text(st.restart, st.restart_unit).c_str() : "none", a.threads,
                    a.threads == 1 ? "" : "s", static_cast<unsigned long long>(pf.result.restart),
                    static_cast<unsigned long long>(pf.result.run_seed), static_cast<unsigned long long>(pf.result.jobs));
    if (!a.out.empty() && !g_stop.load()) {
        auto written = write_file_atomically(a.out, result_json(model, *seq, st, a, r, pf));
        if (!written) {
            std::fprintf(stderr, "qsplan: %s\n", written.error().c_str());
            return 2;
        }
    }
    if (!a.trees.empty() && !g_stop.load()) {
        auto written = write_file_atomically(a.trees, trees_json(model, a.file, trees_max, trees));
        if (!written) {
            std::fprintf(stderr, "qsplan: %s\n", written.error().c_str());
            return 2;
        }
    }
    return r.solved ? 0 : 1;
}

}  // namespace qs::cli
