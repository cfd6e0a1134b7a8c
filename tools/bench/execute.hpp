#pragma once
// Carrying out one run: a qsplan run plans in-process with the worker's own checker (the Model is
// shared, read-only); an OMPL run (--vs-ompl) starts tools/ompl's qsplan_ompl as a child process,
// one per run, because OMPL's QRRT keeps static state between runs (design/facts.md).
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dsl/frontend.hpp"
#include "engine/core/model.hpp"
#include "tools/bench/enumerate.hpp"
#include "tools/bench/record.hpp"
#include "tools/bench/sweep.hpp"

namespace qs::bench {

// One sweep point: its compiled model, the sequences it runs and the settings every run starts from.
struct BenchPoint {
    Assignment assignment;
    Model model;
    std::vector<BenchSequence> sequences;
    Settings settings;  // the file's, with --time/--iterations/--no-simplify applied; seed = base seed
};

struct ExecOptions {
    bool fcl_planning = false;          // --checker fcl: FCL plans too (it is always the fine checker)
    std::string file;                   // the .qs file, for qsplan_ompl
    std::vector<Override> sets;         // --set, for qsplan_ompl
    std::string ompl_bin;               // qsplan_ompl
    std::string ompl_planner = "qrrt";  // qrrt | rrt | rrtconnect
    std::string scratch_dir;            // where qsplan_ompl writes its result files
    unsigned threads = 1;               // --threads: a portfolio run's threads (engine/planner/portfolio.hpp)
};

// qsplan_ompl's `--levels` for `seq` (its level names, comma-separated), or "" when the planner
// cannot run it: QRRT runs every sequence, RRT and RRT-Connect only the trivial one.
[[nodiscard]] std::string ompl_levels(const BenchSequence& seq, const std::string& planner);

// The record's identity and settings, before the run.
[[nodiscard]] RunRecord start_record(const BenchPoint& point, const RunSpec& spec, const std::string& ompl_planner);

class Executor {
public:
    Executor(const std::vector<BenchPoint>& points, ExecOptions options, unsigned workers, const std::atomic<bool>& stop);
    ~Executor();
    Executor(const Executor&) = delete;
    Executor& operator=(const Executor&) = delete;

    // No record when the run was interrupted by `stop`.
    [[nodiscard]] std::optional<RunRecord> operator()(const RunSpec& spec, unsigned worker);

private:
    struct Worker;
    std::optional<RunRecord> run_qsplan(const RunSpec& spec, Worker& w);
    std::optional<RunRecord> run_ompl(const RunSpec& spec);

    const std::vector<BenchPoint>& points_;
    ExecOptions options_;
    std::vector<std::unique_ptr<Worker>> workers_;
    const std::atomic<bool>& stop_;
};

}  // namespace qs::bench
