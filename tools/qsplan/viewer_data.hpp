#pragma once
// The viewer page's data: every pose the page draws, computed here so that its JavaScript does
// no kinematics (tools/qsplan/viewer/viewer.js reads it as `QS_DATA`).
#include <cstdint>
#include <span>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/core/model.hpp"
#include "tools/common/trees_json.hpp"

namespace qs::cli {

// How finely the animation follows the path: states per path segment, at the metric's
// interpolation (engine/core/space.hpp), so that the animated robot moves as the planner checked it.
inline constexpr int kStatesPerSegment = 20;

// The scene, the start and goal, and for a non-empty `path` (full-space configurations back to
// back) every body's world pose at each waypoint and kStatesPerSegment - 1 states between
// waypoints; for each level of `sequence` below the full robot (indices into model.levels,
// smallest first, as a result file names them) the same at the projected configurations.
// A pose is 12 numbers: position x y z, then the rotation row by row. `trees` (a trees file's,
// possibly none) go in as they are; `frame` is the content box (content_box.hpp) the camera
// frames. Layout: viewer.js's header.
[[nodiscard]] nlohmann::json viewer_data(const Model& model, const std::vector<double>& path,
                                         std::span<const std::uint16_t> sequence,
                                         const std::vector<TreeDrawing>& trees);

}  // namespace qs::cli
