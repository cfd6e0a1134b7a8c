// qsplan_ompl: the OMPL side of every qsplan speed claim (issue 5). It plans the problem of a .qs
// file with OMPL 1.5's QRRT (the paper authors' own implementation), RRT or RRT-Connect, on the
// same levels, start, goal, settings and geometry as qsplan, and reports one JSON object.
//
// Interface (stable; `qsplan bench --vs-ompl` runs one process per planning run):
//
//   qsplan_ompl FILE.qs [--planner qrrt|rrt|rrtconnect] [--sequence NAME | --levels A,B,...]
//               [--checker fcl|native] [--seed N] [--time S] [--iterations N] [--no-simplify]
//               [--independent-vertex-rngs] [--set NAME=VALUE]... [--out RESULT.json]
//               [--memory-probe N] [--verbose]
//
//   --planner   qrrt (default): OMPL's QRRT over the chosen sequence.
//               rrt, rrtconnect: OMPL's RRT / RRT-Connect on the full space (the trivial sequence).
//   --sequence  a sequence of the file, by name (qrrt only); default the file's first sequence.
//               `trivial` is the full robot alone unless the file defines a sequence so named.
//   --levels    any sequence, by level names smallest first, the full robot last (`R2,disk_link`):
//               how `qsplan bench --vs-ompl` runs every one of the 2^J sequences it enumerates.
//               Reported under the name of the file's sequence with these levels, if there is
//               one, else under the names joined by commas. With rrt / rrtconnect only the full
//               robot alone is accepted.
//   --checker   fcl (default): qs::FclChecker, FCL on the same geometry, the reference.
//               native: qs::NativeChecker, qsplan's own checker plugged into OMPL, so that the gain
//               of the checker and the gain of qsplan's planner and data layout can be told apart.
//   --seed      ompl::RNG::setSeed (1..2^32-1); default the file's `seed`. OMPL's QRRT draws its
//               tree vertices from a boost RNG it never seeds; runs still repeat.
//   --time      time limit in seconds; default the file's `time`.
//   --iterations   the iteration limit (0: none); default the file's `iterations`.
//   --no-simplify  no shortcutting of the solution, whatever the file says.
//   --set       overrides a top-level `let`, as for `qsplan`.
//   --out       writes the JSON object there, atomically (a temporary file renamed into place).
//   --independent-vertex-rngs   QRRT: seed each level's vertex RNG from --seed and the level
//               (OMPL 1.5 leaves them all at one default seed, so the levels' random vertex
//               choices are correlated; BENCHMARKS.md, "Versus OMPL", measures what that does).
//   --memory-probe N   grows one tree on the full space alone (RRT, or QRRT with the trivial
//               sequence; goal bias 0 and an exact-hit goal, so it never stops early) until it
//               holds N nodes or the time runs out, and reports the heap growth (glibc mallinfo2:
//               bytes in use, arena plus mmap) and the peak-RSS growth (getrusage ru_maxrss) over
//               the solve, divided by the nodes grown (the heap figure is 0 under AddressSanitizer,
//               whose allocator glibc does not see). The heap figure is the one to compare; RSS
//               counts pages, so it needs N in the 10^5 range to mean anything.
//   --verbose   keeps OMPL's informational log on stderr.
//
// Settings taken from the file: range (0: OMPL's default, 0.2 x each level's extent; QRRT gets it
// on every level, which OMPL's wrapper cannot do, see planners.hpp), goal_bias (RRT and every
// QRRT level; RRT-Connect has none), resolution (setLongestValidSegmentFraction of each level),
// iterations (an upper bound on the planner's loop iterations: it counts evaluations of the
// termination condition), simplify (OMPL's shortcutPath, timed apart from the solve).
//
// Output JSON, one object:
//   {"tool":"ompl", "planner":"QRRT"|"RRT"|"RRTConnect", "checker":"fcl"|"native",
//    "file":..., "sequence":name, "levels":[level names, smallest first], "seed":N,
//    "time_limit_s":S, "solved":bool, "time_s":planner solve time, "validity_checks":states
//    checked during the solve, "nodes":tree vertices over all levels, "nodes_per_level":[...],
//    "range_per_level":[...], "path_length":final length (qsplan's metric = OMPL's),
//    "raw_path_length":before simplification, "simplify_s", "simplify_checks",
//    "path":[[full-space qsplan storage coordinates], ...], "peak_rss_kb":ru_maxrss,
//    "memory_probe":{...} with --memory-probe only}
//   On bad input: {"tool":"ompl", "error":message}.
// Exit status: 0 solved (or probe done), 1 not solved, 2 bad input. stdout gets a one-line summary.
#include <sys/resource.h>

#include <cstdio>
#include <cstring>
#include <iostream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>
#include <ompl/util/Console.h>

#include "dsl/frontend.hpp"
#include "tools/common/atomic_file.hpp"
#include "tools/common/cli_args.hpp"
#include "engine/collision/collision.hpp"
#include "engine/collision/fcl_checker.hpp"
#include "tools/ompl/run.hpp"

namespace {

using qs::ompl_bridge::PlannerKind;
using json = nlohmann::json;

struct Args {
    std::string file;
    PlannerKind planner = PlannerKind::Qrrt;
    std::optional<std::string> sequence;
    std::optional<std::string> levels;  // --levels, comma-separated level names
    std::optional<std::uint64_t> iterations;
    bool no_simplify = false;
    bool independent_vertex_rngs = false;
    bool native = false;
    std::optional<std::uint64_t> seed;
    std::optional<double> time;
    qs::CompileOptions compile;
    std::string out;
    std::size_t memory_probe = 0;
    bool verbose = false;
};

const char* kUsage =
    "usage: qsplan_ompl FILE.qs [--planner qrrt|rrt|rrtconnect] [--sequence NAME | --levels A,B,...]\n"
    "                   [--checker fcl|native] [--seed N] [--time S] [--iterations N] [--no-simplify]\n"
    "                   [--independent-vertex-rngs] [--set NAME=VALUE]... [--out RESULT.json]\n"
    "                   [--memory-probe N] [--verbose]\n";

qs::Expected<Args, std::string> parse_args(int argc, char** argv) {
    using qs::cmdline::parse_number;
    Args a;
    const std::vector<std::string_view> args = qs::cmdline::arguments(argc, argv);
    qs::cmdline::Reader in(args);
    while (!in.done()) {
        const std::string_view arg = in.next();
        if (arg == "--verbose" || arg == "--no-simplify" || arg == "--independent-vertex-rngs") {
            (arg == "--verbose" ? a.verbose : arg == "--no-simplify" ? a.no_simplify : a.independent_vertex_rngs) = true;
            continue;
        }
        if (arg.size() < 2 || arg.substr(0, 2) != "--") {
            if (!a.file.empty()) return qs::fail("a second file: " + std::string(arg));
            a.file = arg;
            continue;
        }
        const auto v = in.value();
        if (!v) return qs::fail(std::string(arg) + " needs a value");
        const std::string_view text = *v;
        if (arg == "--planner") {
            if (text == "qrrt") a.planner = PlannerKind::Qrrt;
            else if (text == "rrt") a.planner = PlannerKind::Rrt;
            else if (text == "rrtconnect") a.planner = PlannerKind::RrtConnect;
            else return qs::fail("--planner: qrrt, rrt or rrtconnect, not " + std::string(text));
        } else if (arg == "--sequence") {
            a.sequence = std::string(text);
        } else if (arg == "--levels") {
            if (text.empty()) return qs::fail(std::string("--levels: a comma-separated list of level names"));
            a.levels = std::string(text);
        } else if (arg == "--iterations") {
            a.iterations = parse_number<std::uint64_t>(text);
            if (!a.iterations) return qs::fail("--iterations: not a whole number: " + std::string(text));
        } else if (arg == "--checker") {
            if (text == "fcl") a.native = false;
            else if (text == "native") a.native = true;
            else return qs::fail("--checker: fcl or native, not " + std::string(text));
        } else if (arg == "--seed") {
            a.seed = parse_number<std::uint64_t>(text);
            if (!a.seed) return qs::fail("--seed: not a whole number: " + std::string(text));
        } else if (arg == "--time") {
            a.time = parse_number<double>(text);
            if (!a.time || !(*a.time > 0)) return qs::fail("--time: not a positive number: " + std::string(text));
        } else if (arg == "--set") {
            auto o = qs::parse_override(text);
            if (!o) return qs::fail("--set: " + o.error());
            a.compile.overrides.push_back(*o);
        } else if (arg == "--out") {
            a.out = text;
        } else if (arg == "--memory-probe") {
            const auto n = parse_number<std::size_t>(text);
            if (!n || *n < 2) return qs::fail("--memory-probe: a node count >= 2, not " + std::string(text));
            a.memory_probe = *n;
        } else {
            return qs::fail("unknown option " + std::string(arg));
        }
    }
    if (a.file.empty()) return qs::fail(std::string("no .qs file given"));
    if (a.memory_probe > 0 && a.planner == PlannerKind::RrtConnect)
        return qs::fail(std::string("--memory-probe grows one tree: use --planner rrt or qrrt"));
    if (a.sequence && a.levels) return qs::fail(std::string("--sequence and --levels both name the levels: give one"));
    if (a.sequence && a.planner != PlannerKind::Qrrt && *a.sequence != "trivial")
        return qs::fail(std::string("--sequence applies to --planner qrrt; RRT and RRT-Connect plan on the full space"));
    return a;
}

const char* planner_name(PlannerKind p) {
    switch (p) {
        case PlannerKind::Qrrt: return "QRRT";
        case PlannerKind::Rrt: return "RRT";
        case PlannerKind::RrtConnect: return "RRTConnect";
    }
    return "?";
}

// --levels A,B,...: the levels by name, reported under the file's name for that sequence if it
// has one. Whether OMPL can project them is checked when the spaces are built.
qs::Expected<std::pair<std::string, std::vector<std::uint16_t>>, std::string> levels_by_name(const qs::Model& m,
                                                                                           const Args& a) {
    std::vector<std::uint16_t> levels;
    std::string_view rest = *a.levels;
    while (true) {
        const std::size_t comma = rest.find(',');
        const std::string_view name = rest.substr(0, comma);
        std::size_t k = 0;
        while (k < m.levels.size() && m.levels[k].name != name) ++k;
        if (k == m.levels.size()) {
            std::string known;
            for (const qs::Level& l : m.levels) known += (known.empty() ? "" : ", ") + l.name;
            return qs::fail("--levels: no level '" + std::string(name) + "' in the file (it has: " + known + ")");
        }
        levels.push_back(static_cast<std::uint16_t>(k));
        if (comma == std::string_view::npos) break;
        rest.remove_prefix(comma + 1);
    }
    if (a.planner != PlannerKind::Qrrt && (levels.size() != 1 || !m.levels[levels[0]].full))
        return qs::fail("--levels: RRT and RRT-Connect plan on the full robot alone (--levels " + m.full_level().name + ")");
    for (const qs::Sequence& s : m.problem.sequences)
        if (s.levels == levels) return std::pair{s.name, levels};
    return std::pair{std::string(*a.levels), levels};
}

// The levels to plan on and the name to report them by.
qs::Expected<std::pair<std::string, std::vector<std::uint16_t>>, std::string> choose_levels(const qs::Model& m,
                                                                                          const Args& a) {
    const auto full = static_cast<std::uint16_t>(m.levels.size() - 1);
    if (a.levels && a.memory_probe == 0) return levels_by_name(m, a);
    if (a.planner != PlannerKind::Qrrt || a.memory_probe > 0) return std::pair{std::string("trivial"), std::vector{full}};
    if (!a.sequence) {
        if (m.problem.sequences.empty()) return std::pair{std::string("trivial"), std::vector{full}};
        return std::pair{m.problem.sequences.front().name, m.problem.sequences.front().levels};
    }
    for (const qs::Sequence& s : m.problem.sequences)
        if (s.name == *a.sequence) return std::pair{s.name, s.levels};
    if (*a.sequence == "trivial") return std::pair{std::string("trivial"), std::vector{full}};
    std::string known;
    for (const qs::Sequence& s : m.problem.sequences) known += (known.empty() ? "" : ", ") + s.name;
    return qs::fail("no sequence " + *a.sequence + " in the file (it has: " + known + ")");
}

long peak_rss_kb() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return usage.ru_maxrss;
}

// Atomically: `qsplan bench` reads the file as soon as the child exits, and a kill must leave no
// half-written result.
bool write_json(const std::string& path, const json& j) {
    if (path.empty()) return true;
    if (auto ok = qs::write_file_atomically(path, j.dump() + "\n"); !ok) {
        std::cerr << "qsplan_ompl: " << ok.error() << '\n';
        return false;
    }
    return true;
}

int bad_input(const Args* a, const std::string& message) {
    std::cerr << "qsplan_ompl: error: " << message << '\n';
    if (a) write_json(a->out, json{{"tool", "ompl"}, {"error", message}});
    return 2;
}

}  // namespace

// OMPL's QRRT never frees its level hierarchy (MultiQuotient's destructor is empty); in a
// sanitizer build that known leak must not turn a good run into a failed exit status.
extern "C" const char* __lsan_default_suppressions() { return "leak:MultiQuotient\nleak:libompl.so\n"; }

int main(int argc, char** argv) {
    auto args = parse_args(argc, argv);
    if (!args) {
        std::cerr << kUsage;
        return bad_input(nullptr, args.error());
    }
    const Args& a = *args;
    if (!a.verbose) ompl::msg::setLogLevel(ompl::msg::LOG_WARN);

    auto model = qs::compile_file(a.file, a.compile);
    if (!model) {
        std::cerr << qs::render(model.error());
        return bad_input(&a, a.file + " does not compile");
    }
    const qs::Model& m = *model;
    const std::uint64_t seed = a.seed.value_or(m.problem.settings.seed);
    // Before anything in OMPL can create an RNG.
    if (auto ok = qs::ompl_bridge::seed_ompl(seed); !ok) return bad_input(&a, ok.error());

    auto chosen = choose_levels(m, a);
    if (!chosen) return bad_input(&a, chosen.error());
    const auto& [sequence, levels] = *chosen;

    qs::ompl_bridge::RunOptions options;
    options.planner = a.planner;
    options.levels = levels;
    options.time_limit = a.time.value_or(m.problem.settings.time_limit);
    options.iteration_limit = a.iterations.value_or(m.problem.settings.iteration_limit);
    options.simplify = m.problem.settings.simplify && !a.no_simplify && a.memory_probe == 0;
    options.memory_probe_nodes = a.memory_probe;
    if (a.independent_vertex_rngs) options.vertex_rng_seed = static_cast<std::uint32_t>(seed);

    qs::Expected<qs::ompl_bridge::RunResult, std::string> result = qs::fail(std::string("no run"));
    if (a.native) {
        qs::NativeChecker checker(m);
        result = qs::ompl_bridge::run_ompl(m, checker, options);
    } else {
        qs::FclChecker checker(m);
        result = qs::ompl_bridge::run_ompl(m, checker, options);
    }
    if (!result) return bad_input(&a, result.error());
    const qs::ompl_bridge::RunResult& r = *result;

    json j;
    j["tool"] = "ompl";
    j["planner"] = planner_name(a.planner);
    j["checker"] = a.native ? "native" : "fcl";
    j["file"] = a.file;
    j["sequence"] = sequence;
    json names = json::array();
    for (auto index : levels) names.push_back(m.levels[index].name);
    j["levels"] = names;
    j["seed"] = seed;
    j["time_limit_s"] = options.time_limit;
    j["solved"] = r.solved;
    j["time_s"] = r.time_s;
    j["validity_checks"] = r.validity_checks;
    j["nodes"] = r.nodes;
    j["nodes_per_level"] = r.nodes_per_level;
    j["range_per_level"] = r.range_per_level;
    j["path_length"] = r.path_length;
    j["raw_path_length"] = r.raw_path_length;
    j["simplify_s"] = r.simplify_s;
    j["simplify_checks"] = r.simplify_checks;
    j["path"] = r.path;
    j["peak_rss_kb"] = peak_rss_kb();
    const bool probe = a.memory_probe > 0;
    if (probe) {
        const double nodes = static_cast<double>(r.nodes);
        j["memory_probe"] = {
            {"target_nodes", a.memory_probe},
            {"nodes", r.nodes},
            {"dimension", m.full_level().dimension},
            {"heap_delta_bytes", r.heap_delta_bytes},
            {"rss_delta_bytes", r.rss_delta_bytes},
            {"heap_bytes_per_node", r.nodes > 0 ? static_cast<double>(r.heap_delta_bytes) / nodes : 0.0},
            {"rss_bytes_per_node", r.nodes > 0 ? static_cast<double>(r.rss_delta_bytes) / nodes : 0.0},
        };
    }
    if (!write_json(a.out, j)) return 2;

    char line[512];
    if (probe) {
        std::snprintf(line, sizeof line, "ompl %s memory probe: %llu nodes in %.3f s, %.1f heap bytes/node, %.1f rss bytes/node",
                      planner_name(a.planner), static_cast<unsigned long long>(r.nodes), r.time_s,
                      j["memory_probe"]["heap_bytes_per_node"].get<double>(),
                      j["memory_probe"]["rss_bytes_per_node"].get<double>());
    } else {
        std::snprintf(line, sizeof line, "ompl %s %s checker=%s seed=%llu: %s in %.6f s, %llu checks, %llu nodes, length %.4f",
                      planner_name(a.planner), sequence.c_str(), a.native ? "native" : "fcl",
                      static_cast<unsigned long long>(seed), r.solved ? "solved" : "not solved", r.time_s,
                      static_cast<unsigned long long>(r.validity_checks), static_cast<unsigned long long>(r.nodes),
                      r.path_length);
    }
    std::cout << line << '\n';
    if (probe) return r.nodes > 1 ? 0 : 1;
    return r.solved ? 0 : 1;
}
