#pragma once
// report.html: the bench's summary tables and its plots in one self-contained page (no script,
// no network; the SVG plots inlined as they are written beside it), for a reader who wants the
// whole bench in one file a browser opens.
#include <string>
#include <utility>
#include <vector>

#include "tools/bench/stats.hpp"

namespace qs::bench {

// `plots`: (file name, SVG text) of each plot, in the order shown.
[[nodiscard]] std::string report_html(const Summary& s, const std::string& title,
                                      const std::vector<std::pair<std::string, std::string>>& plots);

}  // namespace qs::bench
