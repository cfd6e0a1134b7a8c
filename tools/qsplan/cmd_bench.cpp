// qsplan bench: runs sequential simplifications many times, logs every run as it ends, and
// summarises (docs/bench.md). This file parses the options and wires tools/bench together.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "dsl/frontend.hpp"
#include "tools/common/atomic_file.hpp"
#include "tools/common/cli_args.hpp"
#include "engine/collision/collision.hpp"
#include "engine/core/setting_names.hpp"
#include "tools/bench/enumerate.hpp"
#include "tools/bench/execute.hpp"
#include "tools/bench/jsonl.hpp"
#include "tools/bench/outputs.hpp"
#include "tools/bench/plan.hpp"
#include "tools/bench/runner.hpp"
#include "tools/bench/sweep.hpp"
#include "tools/qsplan/commands.hpp"
#include "tools/qsplan/endpoints.hpp"
#include "tools/qsplan/interrupt.hpp"

namespace qs::cli {

namespace {

using nlohmann::json;
namespace fs = std::filesystem;
using namespace qs::bench;

constexpr const char* kUsage =
    "usage: qsplan bench FILE.qs [options]\n"
    "       qsplan bench --merge --out DIR SHARD_DIR|RUNS.jsonl...\n"
    "options:\n"
    "  --runs N              runs per sequence (default 10, as the paper)\n"
    "  --seed N              base seed; run i of every sequence uses seed N + i (default: the file's)\n"
    "  --time S              time limit per run in seconds (default: the file's)\n"
    "  --iterations N        iteration limit per run (default: the file's; 0 none)\n"
    "  --sequences SPEC      all (default: all 2^J subsets of the projections), file (the file's own),\n"
    "                        or NAME,NAME,... of the file's sequences; `auto` is the portfolio\n"
    "  --sweep NAME=V1,V2,...|NAME=START:STOP:STEP   sweep a `let` constant (repeatable: product)\n"
    "  --set NAME=VALUE      override a `let` constant for every run\n"
    "  --checker native|fcl  the planning checker (default native; FCL always re-checks paths)\n"
    "  --fiber-base vertex|edge   where QRRT takes a fiber's base on the level below (default: the file's)\n"
    "  --extend whole|partial     what Connect keeps of a blocked step (default: the file's; OMPL: whole)\n"
    "  --motion certified|resolution   how edges are validated (default: the file's; --vs-ompl: resolution)\n"
    "  --no-simplify         do not shortcut paths\n"
    "  --restart none|luby:UNIT   restart every run on the Luby schedule (UNIT iterations)\n"
    "  --threads N           threads of one portfolio run (`auto`, restarts; default 1)\n"
    "  --range-scope level|full   Connect's default range: 0.2 x each level's extent, or the full space's\n"
    "  --resolution-scope level|full   the checking step: resolution x each level's extent, or the full's\n"
    "  --jobs N              parallel runs (default: all cores)\n"
    "  --shard I/N           run only the runs whose index % N == I-1 (1-based I)\n"
    "  --out DIR             output directory (default out/bench-<file stem>)\n"
    "  --resume              continue the bench logged in DIR/runs.jsonl\n"
    "  --force               start over, discarding DIR/runs.jsonl\n"
    "  --vs-ompl             also run OMPL (tools/ompl's qsplan_ompl) on the same seeds\n"
    "  --ompl-planner P      qrrt (default), rrt or rrtconnect\n"
    "  --ompl-bin PATH       qsplan_ompl (default: beside this qsplan)\n"
    "  --no-progress         no progress bar (it is shown only when stderr is a terminal)\n";

struct Options {
    std::string file;
    std::optional<std::uint32_t> runs;
    std::optional<std::uint64_t> seed;
    std::optional<double> time;
    std::optional<std::uint64_t> iterations;
    std::string sequences = "all";
    std::vector<Sweep> sweeps;
    std::vector<Override> sets;
    bool fcl = false;
    std::optional<FiberBase> fiber_base;
    std::optional<Extend> extend;
    std::optional<Motion> motion;
    std::optional<RestartSpec> restart;
    std::optional<Scope> range_scope, resolution_scope;
    unsigned threads = 1;
    bool no_simplify = false;
    unsigned jobs = 0;
    Shard shard;
    std::string out;
    bool resume = false, force = false, progress = true;
    bool vs_ompl = false;
    std::string ompl_planner = "qrrt";
    std::string ompl_bin;
    bool merge = false;
    std::vector<std::string> merge_inputs;
};

Expected<Options, std::string> parse(Args args) {
    using cmdline::parse_number;
    Options o;
    cmdline::Reader in(args);
    while (!in.done()) {
        const std::string_view a = in.next();
        const auto flag = [&](std::string_view name, bool& target) {
            if (a != name) return false;
            target = true;
            return true;
        };
        if (flag("--resume", o.resume) || flag("--force", o.force) || flag("--no-simplify", o.no_simplify) ||
            flag("--vs-ompl", o.vs_ompl) || flag("--merge", o.merge))
            continue;
        if (a == "--no-progress") {
            o.progress = false;
            continue;
        }
        if (a.size() < 2 || a.substr(0, 2) != "--") {
            if (o.merge) {
                o.merge_inputs.emplace_back(a);
                continue;
            }
            if (!o.file.empty()) return fail("a second file: " + std::string(a));
            o.file = a;
            continue;
        }
        const auto v = in.value();
        if (!v) return fail(std::string(a) + " needs a value");
        const std::string_view t = *v;
        const auto bad = [&](const char* what) { return fail(std::string(a) + ": " + what + ", not '" + std::string(t) + "'"); };
        if (a == "--runs") {
            const auto n = parse_number<std::uint32_t>(t);
            if (!n || *n < 1) return bad("a whole number >= 1");
            o.runs = *n;
        } else if (a == "--seed") {
            o.seed = parse_number<std::uint64_t>(t);
            if (!o.seed) return bad("a whole number");
        } else if (a == "--time") {
            o.time = parse_number<double>(t);
            if (!o.time || !(*o.time > 0) || !(*o.time < 1e8)) return bad("a positive number of seconds");
        } else if (a == "--iterations") {
            o.iterations = parse_number<std::uint64_t>(t);
            if (!o.iterations) return bad("a whole number");
        } else if (a == "--sequences") {
            o.sequences = std::string(t);
        } else if (a == "--sweep") {
            auto s = parse_sweep(t);
            if (!s) return fail(s.error());
            for (const Sweep& w : o.sweeps)
                if (w.name == s->name) return fail("--sweep " + s->name + " is given twice");
            o.sweeps.push_back(std::move(*s));
        } else if (a == "--set") {
            auto s = parse_override(t);
            if (!s) return fail("--set: " + s.error());
            o.sets.push_back(*s);
        } else if (a == "--checker") {
            if (t == "fcl") o.fcl = true;
            else if (t == "native") o.fcl = false;
            else return bad("native or fcl");
        } else if (a == "--fiber-base") {
            o.fiber_base = parse_fiber_base(t);
            if (!o.fiber_base) return bad("vertex or edge");
        } else if (a == "--extend") {
            o.extend = parse_extend(t);
            if (!o.extend) return bad("whole or partial");
        } else if (a == "--motion") {
            o.motion = parse_motion(t);
            if (!o.motion) return bad("certified or resolution");
        } else if (a == "--restart") {
            o.restart = parse_restart(t);
            if (!o.restart) return bad("none or luby:UNIT (UNIT a positive number of iterations)");
        } else if (a == "--threads") {
            const auto n = parse_number<unsigned>(t);
            if (!n || *n < 1 || *n > 256) return bad("a whole number from 1 to 256");
            o.threads = *n;
        } else if (a == "--range-scope" || a == "--resolution-scope") {
            const auto sc = parse_scope(t);
            if (!sc) return bad("level or full");
            (a == "--range-scope" ? o.range_scope : o.resolution_scope) = sc;
        } else if (a == "--jobs") {
            const auto n = parse_number<unsigned>(t);
            if (!n || *n < 1) return bad("a whole number >= 1");
            o.jobs = *n;
        } else if (a == "--shard") {
            auto s = parse_shard(t);
            if (!s) return fail(s.error());
            o.shard = *s;
        } else if (a == "--out") {
            o.out = std::string(t);
        } else if (a == "--ompl-planner") {
            if (t != "qrrt" && t != "rrt" && t != "rrtconnect") return bad("qrrt, rrt or rrtconnect");
            o.ompl_planner = std::string(t);
        } else if (a == "--ompl-bin") {
            o.ompl_bin = std::string(t);
        } else {
            return fail("unknown option " + std::string(a));
        }
    }
    if (o.merge) {
        if (o.out.empty()) return fail(std::string("--merge needs --out DIR"));
        if (o.merge_inputs.empty()) return fail(std::string("--merge needs the shards' directories or runs.jsonl files"));
        return o;
    }
    if (o.file.empty()) return fail(std::string("no .qs file given"));
    if (o.resume && o.force) return fail(std::string("--resume and --force contradict each other"));
    for (const Sweep& s : o.sweeps)
        for (const Override& set : o.sets)
            if (set.name == s.name) return fail("'" + s.name + "' is both swept and --set");
    return o;
}

std::string hash_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::uint64_t h = 1469598103934665603ull;  // FNV-1a
    char c;
    while (in.get(c)) {
        h ^= static_cast<unsigned char>(c);
        h *= 1099511628211ull;
    }
    char buf[20];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
    return buf;
}

// What makes two benches the same bench (resume, merge): everything but --jobs, --out,
// --shard and the progress bar. The file is named by its content, so that shards run from
// different checkouts still merge.
json identity(const Options& o, std::uint64_t runs_total, std::uint64_t base_seed) {
    json sweeps = json::array();
    for (const Sweep& s : o.sweeps) sweeps.push_back({{"name", s.name}, {"values", s.values}});
    json sets = json::array();
    for (const Override& s : o.sets) sets.push_back({{"name", s.name}, {"value", s.value}});
    json id = {{"format", "qsplan-bench 1"},
            {"file_stem", fs::path(o.file).stem().string()},
            {"file_hash", hash_file(o.file)},
            {"sets", sets},
            {"sweeps", sweeps},
            {"sequences", o.sequences},
            {"runs", o.runs.value_or(10)},
            {"seed", base_seed},
            {"time", o.time ? json(*o.time) : json(nullptr)},
            {"iterations", o.iterations ? json(*o.iterations) : json(nullptr)},
            {"checker", o.fcl ? "fcl" : "native"},
            {"simplify", !o.no_simplify},
            {"vs_ompl", o.vs_ompl ? o.ompl_planner : std::string()},
            {"runs_total", runs_total}};
    // Only when given, so that benches logged before the option existed still resume.
    if (o.fiber_base) id["fiber_base"] = to_string(*o.fiber_base);
    if (o.extend) id["extend"] = to_string(*o.extend);
    if (o.motion) id["motion"] = to_string(*o.motion);
    if (o.restart) id["restart"] = o.restart->kind == RestartKind::Luby ? "luby:" + std::to_string(o.restart->unit) : "none";
    if (o.threads > 1) id["threads"] = o.threads;
    if (o.range_scope) id["range_scope"] = to_string(*o.range_scope);
    if (o.resolution_scope) id["resolution_scope"] = to_string(*o.resolution_scope);
    return id;
}

std::string setup_text(const json& id, const std::string& file) {
    return "qsplan bench of " + file + "\n" + id.dump() + "\n";
}

// A bench's config.json, checked far enough that reading it cannot throw.
Expected<json, std::string> read_config(const std::string& path) {
    std::ifstream in(path);
    if (!in) return fail("cannot read " + path);
    std::stringstream ss;
    ss << in.rdbuf();
    auto j = json::parse(ss.str(), nullptr, false);
    const auto bad = [&] { return fail(path + " is not a bench's config.json"); };
    if (j.is_discarded() || !j.is_object() || !j.contains("identity") || !j["identity"].is_object() ||
        !j.contains("shard") || !j["shard"].is_string())
        return bad();
    const json& id = j["identity"];
    if (!id.contains("sweeps") || !id["sweeps"].is_array()) return bad();
    for (const auto& sw : id["sweeps"])
        if (!sw.is_object() || !sw.contains("name") || !sw["name"].is_string()) return bad();
    for (const char* key : {"runs_total", "seed", "runs"})
        if (!id.contains(key) || !id[key].is_number_unsigned()) return bad();
    if (!id.contains("file_stem") || !id["file_stem"].is_string()) return bad();
    return j;
}

std::string differences(const json& a, const json& b) {
    std::string out;
    for (const auto& [k, v] : a.items())
        if (!b.contains(k) || b[k] != v) out += (out.empty() ? "" : ", ") + k;
    for (const auto& [k, v] : b.items())
        if (!a.contains(k)) out += (out.empty() ? "" : ", ") + k;
    return out;
}

std::string default_ompl_bin() {
    std::error_code ec;
    const fs::path self = fs::read_symlink("/proc/self/exe", ec);
    if (ec) return "qsplan_ompl";
    return (self.parent_path() / "qsplan_ompl").string();
}

int merge(const Options& o) {
    std::optional<json> id;
    std::vector<RunRecord> runs;
    std::set<std::string> seen;
    std::size_t duplicates = 0;
    std::set<std::string> shards;
    for (const std::string& in : o.merge_inputs) {
        std::string log = in;
        if (fs::is_directory(in)) {
            log = in + "/runs.jsonl";
            const std::string cfg = in + "/config.json";
            if (fs::exists(cfg)) {
                auto c = read_config(cfg);
                if (!c) {
                    std::fprintf(stderr, "qsplan bench: %s\n", c.error().c_str());
                    return 2;
                }
                const json this_id = (*c)["identity"];
                if (!id) id = this_id;
                else if (*id != this_id) {
                    std::fprintf(stderr, "qsplan bench: %s is a different bench (differs in: %s)\n", in.c_str(),
                                 differences(*id, this_id).c_str());
                    return 2;
                }
                if (c->contains("shard")) shards.insert((*c)["shard"].get<std::string>());
            }
        }
        auto contents = read_log(log);
        if (!contents) {
            std::fprintf(stderr, "qsplan bench: %s\n", contents.error().c_str());
            return 2;
        }
        for (const auto& w : contents->warnings) std::fprintf(stderr, "qsplan bench: warning: %s\n", w.c_str());
        for (RunRecord& r : contents->runs) {
            if (!seen.insert(r.key()).second) {
                ++duplicates;
                continue;
            }
            runs.push_back(std::move(r));
        }
    }
    if (duplicates) std::fprintf(stderr, "qsplan bench: %zu runs appear in more than one input; each is kept once\n", duplicates);
    std::sort(runs.begin(), runs.end(), [](const RunRecord& a, const RunRecord& b) { return a.index < b.index; });
    std::error_code ec;
    fs::create_directories(o.out, ec);
    if (ec) {
        std::fprintf(stderr, "qsplan bench: cannot create %s: %s\n", o.out.c_str(), ec.message().c_str());
        return 2;
    }
    std::string text;
    for (const RunRecord& r : runs) text += to_json(r).dump() + "\n";
    if (auto ok = write_file_atomically(o.out + "/runs.jsonl", text); !ok) {
        std::fprintf(stderr, "qsplan bench: %s\n", ok.error().c_str());
        return 2;
    }
    OutputMeta meta;
    std::uint64_t expected = 0;
    if (id) {
        expected = id->value("runs_total", std::uint64_t{0});
        meta.stem = id->value("file_stem", std::string("bench"));
        meta.base_seed = id->value("seed", std::uint64_t{0});
        meta.runs_per_sequence = id->value("runs", 0u);
        for (const auto& s : (*id)["sweeps"]) meta.sweep_names.push_back(s["name"].get<std::string>());
        meta.setup = setup_text(*id, meta.stem);
        const json cfg = {{"identity", *id}, {"shard", "1/1"}, {"merged_from", std::vector<std::string>(shards.begin(), shards.end())}};
        if (auto ok = write_file_atomically(o.out + "/config.json", cfg.dump(2) + "\n"); !ok) {
            std::fprintf(stderr, "qsplan bench: %s\n", ok.error().c_str());
            return 2;
        }
    } else {
        meta.stem = "bench";
        std::set<std::string> names;
        for (const RunRecord& r : runs)
            for (const auto& [n, v] : r.sweep) names.insert(n);
        meta.sweep_names.assign(names.begin(), names.end());
    }
    meta.runs_expected = expected;
    auto written = write_outputs(o.out, runs, meta);
    if (!written) {
        std::fprintf(stderr, "qsplan bench: %s\n", written.error().c_str());
        return 2;
    }
    std::printf("merged %zu runs%s into %s/summary.md\n", runs.size(),
                expected ? (" of " + std::to_string(expected)).c_str() : "", o.out.c_str());
    if (expected && runs.size() < expected)
        std::fprintf(stderr, "qsplan bench: %llu runs are missing: a shard is not finished or not given\n",
                     static_cast<unsigned long long>(expected - runs.size()));
    return 0;
}

// A phase's failure: the whole text for stderr (the command then exits with 2).
using Failure = std::string;
Unexpected<Failure> said(const std::string& what) { return fail("qsplan bench: " + what + "\n"); }

// Every sweep point compiled up front: a bad value fails before any run starts, and a swept
// constant that changes the quotients (a links count) gets its own enumeration.
Expected<std::vector<BenchPoint>, Failure> compile_points(const Options& o) {
    std::vector<BenchPoint> points;
    for (Assignment& a : assignments(o.sweeps)) {
        CompileOptions co;
        co.overrides = o.sets;
        co.overrides.insert(co.overrides.end(), a.values.begin(), a.values.end());
        auto model = compile_file(o.file, co);
        if (!model) return fail((a.label.empty() ? "" : "qsplan bench: with " + a.label + ":\n") + render(model.error()));
        for (const Override& v : co.overrides) {
            const bool known = std::any_of(model->constants.begin(), model->constants.end(),
                                           [&](const Constant& c) { return c.name == v.name; });
            if (!known) return said(o.file + " has no top-level `let " + v.name + "`");
        }
        auto seqs = select_sequences(*model, o.sequences);
        if (!seqs) return said((a.label.empty() ? "" : a.label + ": ") + seqs.error());
        if (seqs->empty()) return said("no sequence to run");
        BenchPoint p;
        p.settings = model->problem.settings;
        if (o.time) p.settings.time_limit = *o.time;
        if (o.iterations) p.settings.iteration_limit = *o.iterations;
        if (o.no_simplify) p.settings.simplify = false;
        if (o.fiber_base) p.settings.fiber_base = *o.fiber_base;
        if (o.extend) p.settings.extend = *o.extend;
        if (o.motion) p.settings.motion = *o.motion;
        if (o.restart) {
            p.settings.restart = o.restart->kind;
            p.settings.restart_unit = o.restart->unit;
        }
        if (o.range_scope) p.settings.range_scope = *o.range_scope;
        if (o.resolution_scope) p.settings.resolution_scope = *o.resolution_scope;
        if (o.vs_ompl && p.settings.motion == Motion::Certified) {
            if (o.motion)
                return said("--vs-ompl compares like with like, and OMPL checks states at its resolution: drop "
                            "--motion certified");
            // OMPL checks states a resolution apart: so does qsplan here. Its paths are still
            // certified afterwards, and the share that fail is reported.
            p.settings.motion = Motion::Resolution;
            p.settings.clearance = 0;
        }
        if (o.vs_ompl && p.settings.extend != Extend::Whole) {
            // OMPL's RRT and QRRT keep nothing of a blocked step: the two sides would plan differently.
            return said("--vs-ompl compares like with like, and OMPL keeps only whole steps; " + o.file +
                        " asks for `extend partial`: add --extend whole");
        }
        if (o.vs_ompl && (p.settings.range_scope == Scope::Full || p.settings.resolution_scope == Scope::Full ||
                          (p.settings.range == 0 && p.settings.range_fraction != 0.2))) {
            // OMPL 1.5.2's QRRT gives every level 0.2 and 0.01 of its own extent (design/facts.md).
            return said("--vs-ompl compares like with like, and OMPL's QRRT takes range and resolution per level; " +
                        o.file + " asks otherwise: drop `of full` (or --range-scope/--resolution-scope full)");
        }
        {
            NativeChecker checker(*model);
            const std::size_t full = model->levels.size() - 1;
            for (const char* what : {"start", "goal"}) {
                const auto& q = what[0] == 's' ? model->problem.start : model->problem.goal;
                if (const auto c = checker.find_contact(full, q.data()))
                    return fail(endpoint_collision(*model, what, *c, a.label.empty() ? "" : "with " + a.label));
            }
        }
        p.assignment = std::move(a);
        p.model = std::move(*model);
        p.sequences = std::move(*seqs);
        points.push_back(std::move(p));
    }
    return points;
}

// The bench's runs (`all`, over every shard) and this shard's (`mine`).
struct RunPlan {
    std::vector<RunSpec> all, mine;
};

Expected<RunPlan, Failure> plan_runs(const Options& o, const std::vector<BenchPoint>& points, std::uint32_t runs,
                                     std::uint64_t base_seed, const ExecOptions& eo) {
    if (o.vs_ompl && access(eo.ompl_bin.c_str(), X_OK) != 0)
        return said("--vs-ompl needs qsplan_ompl, not found at " + eo.ompl_bin + " (--ompl-bin PATH)");
    RunPlan plan;
    plan.all = build_runs(points, runs, base_seed, o.vs_ompl ? o.ompl_planner : std::string());
    if (o.vs_ompl) {
        std::size_t ompl_runs = 0;
        for (const RunSpec& s : plan.all) ompl_runs += s.tool == Tool::Ompl;
        if (ompl_runs == 0)
            return said("--vs-ompl: OMPL's " + o.ompl_planner + " runs only the trivial sequence, and none is selected");
        std::fprintf(stderr, "qsplan bench: --vs-ompl: both sides check edges at states a resolution apart (qsplan plans "
                             "with motion resolution); OMPL's paths are also certified (\"OMPL paths not certified\")\n");
    }
    for (const RunSpec& s : plan.all)
        if (o.shard.contains(s.index)) plan.mine.push_back(s);
    return plan;
}

// The output directory made, and with --resume what its log already holds (after checking that
// it is this bench's); without, a refusal to overwrite a log unless --force.
Expected<LogContents, Failure> open_output(const Options& o, const json& cfg, const std::string& cfg_path,
                                           const std::string& log_path) {
    std::error_code ec;
    fs::create_directories(o.out + "/tmp", ec);
    if (ec) return said("cannot create " + o.out + ": " + ec.message());
    LogContents previous;
    if (o.resume && fs::exists(cfg_path)) {
        auto old = read_config(cfg_path);
        if (!old) return said(old.error());
        if ((*old)["identity"] != cfg["identity"] || (*old)["shard"] != cfg["shard"]) {
            const std::string diff =
                (*old)["shard"] != cfg["shard"] ? std::string("shard") : differences((*old)["identity"], cfg["identity"]);
            return said("--resume: " + o.out + " holds a different bench (differs in: " + diff +
                        "); give the same options or a new --out");
        }
    }
    if (o.resume) {
        auto contents = read_log(log_path);
        if (!contents) return said(contents.error());
        previous = std::move(*contents);
        for (const auto& w : previous.warnings) std::fprintf(stderr, "qsplan bench: warning: %s\n", w.c_str());
    } else if (!o.force && fs::exists(log_path) && fs::file_size(log_path, ec) > 0) {
        return said(log_path + " already holds runs: --resume to continue that bench, --force to start over");
    }
    return previous;
}

// Which runs are done (the log's, matched against this shard's plan by identity and seed, into
// `records`) and which are still to run.
Expected<std::vector<RunSpec>, Failure> runs_to_do(const std::vector<BenchPoint>& points, const std::vector<RunSpec>& mine,
                                                  LogContents& previous, const std::string& log_path,
                                                  std::vector<RunRecord>& records) {
    std::map<std::string, const RunSpec*> by_key;
    for (const RunSpec& s : mine)
        by_key[run_key(points[s.assignment].assignment.label, s.tool, points[s.assignment].sequences[s.sequence].name, s.run)] = &s;
    std::set<std::uint64_t> done;
    for (RunRecord& r : previous.runs) {
        const auto it = by_key.find(r.key());
        if (it == by_key.end() || it->second->index != r.index || it->second->seed != r.seed)
            return said("--resume: " + log_path + " has a run (" + r.key() + ") that this bench does not plan");
        if (!done.insert(r.index).second) continue;  // a duplicate line: the run counts once
        records.push_back(std::move(r));
    }
    std::vector<RunSpec> todo;
    for (const RunSpec& s : mine)
        if (!done.count(s.index)) todo.push_back(s);
    return todo;
}

// The runs of `todo` on the pool, each appended to the log as it finishes (and to `records`).
// Returns the command's status when the bench cannot go on to its summary (a write failed, or
// a signal stopped it early), else nullopt.
std::optional<int> execute_runs(const Options& o, const std::vector<BenchPoint>& points, const ExecOptions& eo,
                                const std::vector<RunSpec>& mine, const std::vector<RunSpec>& todo, LogWriter& writer,
                                const std::string& log_path, std::vector<RunRecord>& records, std::size_t& finished_runs) {
    // SIGINT/SIGTERM: no new run starts, running plans stop within an iteration and are not
    // logged; a second signal exits at once (every finished run is already on disk).
    const std::atomic<bool>& stop = install_interrupt_handlers();

    const unsigned jobs = o.jobs ? o.jobs : std::max(1u, std::thread::hardware_concurrency());
    Executor exec(points, eo, jobs, stop);
    std::optional<ProgressBar> bar;
    if (o.progress && isatty(2) && !todo.empty()) bar.emplace(mine.size(), mine.size() - todo.size());
    std::string write_error;
    std::size_t failed_runs = 0;
    const Finished finished = [&](RunRecord&& r) {
        if (auto ok = writer.append(r); !ok) {
            write_error = ok.error();
            return false;
        }
        if (!r.error.empty() && failed_runs++ == 0)
            std::fprintf(stderr, "%sqsplan bench: warning: run %llu (%s %s) could not be carried out: %s\n", bar ? "\n" : "",
                         static_cast<unsigned long long>(r.index), r.tool.c_str(), r.sequence.c_str(), r.error.c_str());
        records.push_back(std::move(r));
        return true;
    };
    const auto progress = [&](std::size_t n) {
        if (bar) bar->update(n);
    };
    const PoolResult pool = run_pool(todo, jobs, std::ref(exec), finished, stop, progress);
    if (bar) bar->finish();
    std::error_code ec;
    fs::remove(o.out + "/tmp", ec);
    finished_runs = pool.finished;

    if (!write_error.empty()) {
        std::fprintf(stderr, "qsplan bench: %s\n", write_error.c_str());
        return 2;
    }
    if (pool.stopped && records.size() < mine.size()) {
        std::fprintf(stderr, "qsplan bench: interrupted; %zu of %zu runs are in %s, --resume continues\n", records.size(), mine.size(),
                     log_path.c_str());
        return kInterruptedStatus;
    }
    if (failed_runs)
        std::fprintf(stderr, "qsplan bench: warning: %zu runs could not be carried out (logged with an \"error\", left out of the statistics)\n",
                     failed_runs);
    return std::nullopt;
}

}  // namespace

int bench(Args args) {
    for (const auto a : args)
        if (a == "--help" || a == "-h") {
            std::fputs(kUsage, stdout);
            return 0;
        }
    auto parsed = parse(args);
    if (!parsed) {
        std::fprintf(stderr, "qsplan bench: %s\n%s", parsed.error().c_str(), kUsage);
        return 2;
    }
    Options o = std::move(*parsed);
    if (o.merge) return merge(o);
    const auto failed = [](const Failure& text) {
        std::fputs(text.c_str(), stderr);
        return 2;
    };

    auto compiled = compile_points(o);
    if (!compiled) return failed(compiled.error());
    const std::vector<BenchPoint>& points = *compiled;
    const std::uint64_t base_seed = o.seed.value_or(points.front().model.problem.settings.seed);
    const std::uint32_t runs = o.runs.value_or(10);

    ExecOptions eo;
    eo.fcl_planning = o.fcl;
    eo.file = o.file;
    eo.sets = o.sets;
    eo.ompl_planner = o.ompl_planner;
    eo.threads = o.threads;
    eo.ompl_bin = o.ompl_bin.empty() ? default_ompl_bin() : o.ompl_bin;
    const auto plan = plan_runs(o, points, runs, base_seed, eo);
    if (!plan) return failed(plan.error());

    const json id = identity(o, plan->all.size(), base_seed);
    if (o.out.empty()) o.out = "out/bench-" + fs::path(o.file).stem().string();
    eo.scratch_dir = o.out + "/tmp";
    const std::string log_path = o.out + "/runs.jsonl";
    const std::string cfg_path = o.out + "/config.json";
    const json cfg = {{"identity", id}, {"shard", o.shard.text()}};
    auto previous = open_output(o, cfg, cfg_path, log_path);
    if (!previous) return failed(previous.error());
    std::vector<RunRecord> records;
    const auto todo = runs_to_do(points, plan->mine, *previous, log_path, records);
    if (!todo) return failed(todo.error());

    if (auto ok = write_file_atomically(cfg_path, cfg.dump(2) + "\n"); !ok) return failed("qsplan bench: " + ok.error() + "\n");
    auto writer = LogWriter::open(log_path, previous->valid_bytes, !o.resume);
    if (!writer) return failed("qsplan bench: " + writer.error() + "\n");
    std::size_t finished_runs = 0;
    if (const auto status = execute_runs(o, points, eo, plan->mine, *todo, *writer, log_path, records, finished_runs)) return *status;

    OutputMeta meta;
    meta.stem = fs::path(o.file).stem().string();
    for (const Sweep& s : o.sweeps) meta.sweep_names.push_back(s.name);
    meta.runs_expected = plan->mine.size();
    meta.base_seed = base_seed;
    meta.runs_per_sequence = runs;
    meta.setup = setup_text(id, o.file);
    auto written = write_outputs(o.out, records, meta);
    if (!written) return failed("qsplan bench: " + written.error() + "\n");
    std::printf("%zu runs (%zu new) in %s; summary: %s/summary.md, %s/report.html\n", records.size(), finished_runs,
                log_path.c_str(), o.out.c_str(), o.out.c_str());
    return 0;
}

}  // namespace qs::cli
