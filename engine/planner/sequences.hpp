#pragma once
// The sequences of quotient spaces a model allows, and the candidates of `sequence auto`.
// With J projections (every level but the full robot) there are 2^J sequences (the paper's N(J)):
// each subset of the projections in dimension order, then the full robot. The empty subset is
// the trivial sequence (plain RRT). `qsplan bench` enumerates them all (tools/bench/enumerate.hpp);
// the planner's portfolio (engine/planner/portfolio.hpp) takes a pruned few.
#include <cstdint>
#include <string>
#include <vector>

#include "engine/core/model.hpp"

namespace qs {

// The paper's name: "QRRT_(" + dimensions joined by commas + ")".
[[nodiscard]] std::string paper_name(const Model& model, const std::vector<std::uint16_t>& levels);

// All 2^J subsets that check_sequence accepts (subsets of levels that do not nest are left out),
// ordered by size (trivial first), then by level indices, named by paper_name; names that two
// subsets share (levels of equal dimension) get the level names appended: "QRRT_(2,3)[R2,SE2]".
// Empty for J > 20 (2^20 sequences is past any bench).
[[nodiscard]] std::vector<Sequence> enumerate_sequences(const Model& model);

// The pruned enumeration `sequence auto` falls back on: the trivial sequence, each projection
// alone, every second projection counted down from the one below the full robot, the others
// (every second from the one below that), and all projections; those check_sequence accepts,
// without repeats, in that order. Where the bundled robots' best sequences lie (robots/README.md):
// plain RRT, one projection, or every second one.
[[nodiscard]] std::vector<Sequence> pruned_sequences(const Model& model);

// The candidates of `sequence auto`: the file's sequences when it names two or more, else the
// pruned enumeration (one named sequence leaves nothing to choose among).
[[nodiscard]] std::vector<Sequence> auto_candidates(const Model& model);

}  // namespace qs
