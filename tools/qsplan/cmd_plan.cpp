// qsplan FILE.qs [--out PATH.json] [--trees TREES.json [--trees-max N]] [--seed N] [--time S]
//                [--iterations N] [--sequence NAME] [--checker native|fcl] [--fiber-base vertex|edge]
//                [--extend whole|partial] [--motion certified|resolution] [--clearance D]
//                [--no-simplify] [--set NAME=VALUE]...
// Compiles the file, checks start and goal, plans with QRRT, prints a summary and writes the
// result as JSON (whole or not at all), and with --trees each level's tree (tools/common/trees_json.hpp),
// solved or not: an unsolved run's trees show where it got stuck. Exit 0 solved, 1 not solved within the limits, 2 bad
// input, 130 interrupted (SIGINT/SIGTERM; no output file then).
#include <atomic>
#include <cmath>
#include <cstdio>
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
#include "engine/planner/qrrt.hpp"
#include "engine/core/space.hpp"
#include "tools/qsplan/commands.hpp"
#include "tools/qsplan/endpoints.hpp"
#include "tools/qsplan/interrupt.hpp"

namespace qs::cli {

namespace {

constexpr const char* kUsage =
    "usage: qsplan FILE.qs [--out PATH.json] [--trees TREES.json [--trees-max N]] [--seed N]\n"
    "                      [--time SECONDS] [--iterations N]\n"
    "                      [--sequence NAME] [--checker native|fcl] [--fiber-base vertex|edge]\n"
    "                      [--extend whole|partial] [--motion certified|resolution] [--clearance D]\n"
    "                      [--no-simplify] [--set NAME=VALUE]...\n";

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
            arg == "--clearance" || arg == "--set" || arg == "--trees" || arg == "--trees-max") {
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
            {"certified_edges", r.certified_edges}, {"clearance_queries", r.certify_states}};
}

std::string result_json(const Model& m, const Sequence& seq, const Settings& st, const PlanArgs& a, const PlanResult& r) {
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

    if (model.problem.sequences.empty()) {
        std::fprintf(stderr, "qsplan: %s has no sequence to plan with\n", a.file.c_str());
        return 2;
    }
    const Sequence* seq = &model.problem.sequences.front();
    if (!a.sequence.empty()) {
        seq = nullptr;
        for (const auto& s : model.problem.sequences)
            if (s.name == a.sequence) seq = &s;
        if (!seq) {
            std::string known;
            for (const auto& s : model.problem.sequences) known += "\n  " + s.name + " = " + sequence_text(model, s);
            std::fprintf(stderr, "qsplan: %s has no sequence '%s'; its sequences are:%s\n", a.file.c_str(),
                         a.sequence.c_str(), known.c_str());
            return 2;
        }
    }
    if (auto ok = check_sequence(model, *seq); !ok) {
        std::fprintf(stderr, "qsplan: %s: %s\n", a.file.c_str(), ok.error().c_str());
        return 2;
    }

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
    if (!a.out.empty() && !g_stop.load()) {
        auto written = write_file_atomically(a.out, result_json(model, *seq, st, a, r));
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
