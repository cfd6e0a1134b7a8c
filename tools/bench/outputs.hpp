#pragma once
// Everything a bench writes besides runs.jsonl, from the finished runs alone (so --merge writes
// the same files an unsharded bench does): summary.json, summary.md, the OMPL benchmark log(s),
// the plots, and report.html (tools/bench/report.hpp: the tables and plots in one page). Each file
// is written to a temporary file and renamed into place.
#include <cstdint>
#include <string>
#include <vector>

#include "engine/core/expected.hpp"
#include "tools/bench/record.hpp"

namespace qs::bench {

struct OutputMeta {
    std::string stem;                      // the .qs file's stem: plot titles, OMPL experiment name
    std::vector<std::string> sweep_names;  // one runtime_vs_<name>.svg each
    std::uint64_t runs_expected = 0;
    std::uint64_t base_seed = 0;
    std::uint32_t runs_per_sequence = 0;
    std::string setup;                     // the OMPL log's setup text
};

// OMPL log name of a sweep point: "ompl.log" without sweeps, else "ompl_alpha=0.115.log".
[[nodiscard]] std::string ompl_log_name(const std::string& assignment);

// Returns the paths written.
[[nodiscard]] Expected<std::vector<std::string>, std::string> write_outputs(const std::string& dir, const std::vector<RunRecord>& runs,
                                                                            const OutputMeta& meta);

}  // namespace qs::bench
