#pragma once
// The bench's run order and its shards. Runs are numbered over the whole bench, sweep point by
// sweep point, then run index, then sequence (then qsplan before OMPL for --vs-ompl), so a bench
// cut short has results for every sequence. `--shard I/N` (1-based I) takes the runs whose index
// % N == I - 1: N shards are disjoint, together complete, and each is spread over all sequences.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "engine/core/expected.hpp"
#include "tools/bench/execute.hpp"
#include "tools/bench/record.hpp"

namespace qs::bench {

struct Shard {
    std::uint32_t index = 1, count = 1;

    [[nodiscard]] bool contains(std::uint64_t run_index) const { return run_index % count == index - 1; }
    [[nodiscard]] std::string text() const { return std::to_string(index) + "/" + std::to_string(count); }
};

[[nodiscard]] Expected<Shard, std::string> parse_shard(std::string_view text);

// `ompl_planner` empty: qsplan runs only; else also one OMPL run after each qsplan run that
// qsplan_ompl can carry out (ompl_levels non-empty). Seeds: base_seed + run index.
[[nodiscard]] std::vector<RunSpec> build_runs(const std::vector<BenchPoint>& points, std::uint32_t runs,
                                              std::uint64_t base_seed, const std::string& ompl_planner);

}  // namespace qs::bench
