#pragma once
// One benchmark run: what is planned (RunSpec) and what it gave (RunRecord, one JSON line of
// runs.jsonl). A run is identified by (assignment label, tool, sequence name, run index); its
// seed is base seed + run index, the same for every sequence and tool at that index, so that
// sequences and planners are compared on the same seeds.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/core/expected.hpp"

namespace qs::bench {

enum class Tool : std::uint8_t { Qsplan, Ompl };
[[nodiscard]] const char* to_string(Tool tool);

struct RunSpec {
    std::uint64_t index = 0;       // position in the whole bench's run order (shards: index % N)
    std::uint32_t assignment = 0;  // into the bench's assignments
    std::uint32_t sequence = 0;    // into that assignment's sequences
    std::uint32_t run = 0;         // 0 .. runs-1
    std::uint64_t seed = 0;
    Tool tool = Tool::Qsplan;
};

struct RunRecord {
    std::uint64_t index = 0;
    std::string tool = "qsplan";    // "qsplan" | "ompl"
    std::string planner = "QRRT";   // qsplan: QRRT; ompl: QRRT | RRT | RRTConnect
    std::string assignment;         // "" without sweeps, else "alpha=0.115"
    std::vector<std::pair<std::string, double>> sweep;
    std::string sequence;
    std::vector<std::string> levels;
    std::vector<int> dims;
    int dof = 0;                    // dimension of the full level
    std::uint32_t run = 0;
    std::uint64_t seed = 0;
    double time_limit_s = 0;
    std::uint64_t iteration_limit = 0;
    bool solved = false;
    std::string stop;               // solved | time | iterations | invalid_path | error
    double time_s = 0;              // solve time, path shortcutting excluded
    double simplify_time_s = 0;
    double recheck_time_s = 0;      // within time_s: the fine re-check of connected paths (qsplan only)
    std::uint64_t iterations = 0;   // GrowQRRT calls (0 for OMPL runs: it does not report them)
    std::uint64_t collision_checks = 0;  // during the solve, shortcutting's apart
    std::uint64_t simplify_checks = 0;
    std::vector<std::uint64_t> nodes;  // per level
    double path_length = 0;         // final path (0 when unsolved)
    std::uint64_t waypoints = 0;
    std::string error;              // non-empty: the run could not be carried out
    std::string path_fault;         // an OMPL path that `qsplan verify --sampled` rejects: where it fails
    // An OMPL path that passes that check: whether it also passes the certificate (`qsplan
    // verify`: proven free along every edge), 1 or 0; -1 when not asked (qsplan runs, unsolved).
    int certified = -1;
    std::string solved_by;          // portfolio runs that solved: the candidate that did
    std::uint64_t restart = 0;      // and its restart index

    [[nodiscard]] std::string key() const;
};

// The identity a spec and its record share.
[[nodiscard]] std::string run_key(const std::string& assignment, Tool tool, const std::string& sequence, std::uint32_t run);

[[nodiscard]] nlohmann::json to_json(const RunRecord& r);
[[nodiscard]] Expected<RunRecord, std::string> record_from_json(const nlohmann::json& j);

}  // namespace qs::bench
