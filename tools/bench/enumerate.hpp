#pragma once
// The sequential simplifications a bench runs. With J projections (every level but the full
// robot) there are 2^J sequences (the paper's N(J)): each subset of the projections in
// dimension order, then the full robot. The empty subset is the trivial sequence (plain RRT).
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "engine/core/expected.hpp"
#include "engine/core/model.hpp"

namespace qs::bench {

struct BenchSequence {
    std::string name;                   // "QRRT_(2,4)"; a file's own name with --sequences file
    std::vector<std::uint16_t> levels;  // indices into Model::levels, smallest first, full last
    std::vector<std::string> level_names;
    std::vector<int> dims;
    // "auto": the portfolio (engine/planner/portfolio.hpp) over `candidates`; levels stays empty.
    std::vector<Sequence> candidates;

    [[nodiscard]] bool portfolio() const { return !candidates.empty(); }
    [[nodiscard]] bool trivial() const { return levels.size() == 1; }
    [[nodiscard]] Sequence as_sequence() const { return {name, levels}; }
};

// The paper's name: "QRRT_(" + dimensions joined by commas + ")".
[[nodiscard]] std::string paper_name(const Model& model, const std::vector<std::uint16_t>& levels);

// All 2^J subsets, ordered by size (trivial first), then by level indices. Subsets that
// check_sequence rejects (two levels that do not nest) are left out. Names that two subsets
// share (levels of equal dimension) get the level names appended: "QRRT_(2,3)[R2,SE2]".
[[nodiscard]] std::vector<BenchSequence> all_sequences(const Model& model);

// The file's own named sequences, in the file's order.
[[nodiscard]] std::vector<BenchSequence> file_sequences(const Model& model);

// `spec` is "all", "file" or a comma-separated list of the file's sequence names (a name of the
// enumeration, such as QRRT_(2,4), or "trivial", is accepted too; commas inside parentheses
// belong to the name). "auto" is the portfolio of auto_candidates (engine/planner/sequences.hpp),
// run as one sequence. The error names what is unknown.
[[nodiscard]] Expected<std::vector<BenchSequence>, std::string> select_sequences(const Model& model,
                                                                                 std::string_view spec);

}  // namespace qs::bench
