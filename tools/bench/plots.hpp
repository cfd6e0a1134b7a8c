#pragma once
// The bench's pictures as standalone SVG (a browser opens them; no plotting library needed):
//   runtime_vs_dof: per sweep point's dof, the paper's min (square), max (disk), mean (triangle)
//                   and trivial (cross) of the per-sequence mean times (figures 4-8, left);
//   histogram:      sequences by mean time for the sweep point with the most dofs (right);
//   runtime_vs_sweep: mean time of each sequence against one swept constant, the trivial
//                   sequence bold black (figure 10).
// A time axis turns logarithmic when its values span more than a factor 30.
#include <string>

#include "tools/bench/stats.hpp"

namespace qs::bench {

[[nodiscard]] std::string plot_runtime_vs_dof(const Summary& s, const std::string& title);
[[nodiscard]] std::string plot_histogram(const Summary& s, const std::string& title);
// Empty when no group carries a value of `sweep`.
[[nodiscard]] std::string plot_runtime_vs_sweep(const Summary& s, const std::string& sweep, const std::string& title);

}  // namespace qs::bench
