#pragma once
// OMPL's benchmark log format (ompl::tools::Benchmark::saveResultsToStream, OMPL 1.5), so that
// ompl_benchmark_statistics.py turns a bench into its sqlite database and Planner Arena shows
// it. The script reads one experiment per file, so a bench writes one log per sweep point.
// Each sequence is one "planner" ("QRRT_(2,4)"; OMPL's runs of it: "ompl_QRRT_(2,4)").
#include <cstdint>
#include <string>
#include <vector>

#include "tools/bench/record.hpp"

namespace qs::bench {

struct OmplLogMeta {
    std::string experiment;  // "narrow_passage" or "narrow_passage alpha=0.115"
    std::string setup;       // free text: file, options
    std::string host, date, cpu;
    std::uint64_t seed = 0;
    double time_limit_s = 0;
    std::uint32_t runs_per_planner = 0;
    double total_time_s = 0;  // wall time spent on the runs
};

// `runs`: one sweep point's runs (any order; written in index order).
[[nodiscard]] std::string ompl_log(const OmplLogMeta& meta, std::vector<RunRecord> runs);

// This machine's host name and CPU model, for the log header.
[[nodiscard]] std::string host_name();
[[nodiscard]] std::string cpu_model();
[[nodiscard]] std::string now_text();  // "2026-12-14 06:10:00" (UTC)

}  // namespace qs::bench
