#pragma once
// Parameter sweeps: `--sweep NAME=v1,v2,...` or `--sweep NAME=start:stop:step` (stop included
// when the steps reach it within 1e-9 of the step; a negative step counts down, as the paper's
// alpha = 0.34 ... 0.25). Several sweeps make their Cartesian product, the first outermost.
#include <string>
#include <string_view>
#include <vector>

#include "dsl/frontend.hpp"
#include "engine/core/expected.hpp"

namespace qs::bench {

struct Sweep {
    std::string name;
    std::vector<double> values;
};

// One point of the product: the overrides for compile_file and its label "alpha=0.115"
// ("" without sweeps; several joined by ','). Labels identify runs in the log.
struct Assignment {
    std::vector<Override> values;
    std::string label;
};

[[nodiscard]] Expected<Sweep, std::string> parse_sweep(std::string_view text);
[[nodiscard]] std::vector<Assignment> assignments(const std::vector<Sweep>& sweeps);

// Shortest text that reads back as the same double ("0.115", "5", "1e-07").
[[nodiscard]] std::string format_number(double v);

}  // namespace qs::bench
