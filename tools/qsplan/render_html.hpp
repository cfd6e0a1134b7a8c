#pragma once
// `qsplan render ... -o SCENE.html`: the interactive 3D viewer as one self-contained HTML page
// that works from file:// without a network. Debian's libjs-three (three.js r111 and its
// OrbitControls) is read when the page is made and inlined into it, never kept in the repository.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "engine/core/expected.hpp"
#include "engine/core/model.hpp"
#include "tools/common/trees_json.hpp"

namespace qs::cli {

// Where three.js is read from: $QSPLAN_THREE_DIR if set (a three.js installed elsewhere, or
// tests of its absence), else libjs-three's /usr/share/javascript/three. The directory must hold
// three.js and examples/js/controls/OrbitControls.js.
[[nodiscard]] std::string three_dir();

// The page for `model` with its path (full-space configurations back to back, or none) and the
// levels of the sequence that planned it (indices into model.levels, smallest first), and the
// planner's trees (a trees file's, or none). The error names a missing or unusable three.js file
// and says which package provides it.
[[nodiscard]] Expected<std::string, std::string> render_html(const Model& model, const std::vector<double>& path,
                                                             std::span<const std::uint16_t> sequence,
                                                             const std::vector<TreeDrawing>& trees);

}  // namespace qs::cli
