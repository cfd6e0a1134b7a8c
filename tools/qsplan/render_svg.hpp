#pragma once
// `qsplan render ... -o SCENE.svg`: the scene as the paper's figures draw it. The obstacles, the
// robot at its start (green) and goal (red), the path as a sequence of robot poses with the trace
// of its base (or a fixed arm's tip), the planner's trees under them, one colour per level (figure
// 3), and below one small panel per quotient space with its robot at the projected start and goal
// (figures 3, 5 and 9). Each view is framed on the content (content_box.hpp), not on the world's
// bounds. A planar world gets one top view; a spatial one three orthographic views side by side,
// labelled: top (x right, y up), front (x right, z up) and side (y right, z up).
//
// Structure, for readers and tests: each main view is a <g class="view" id="view-top|front|side">
// holding its frame (<rect class="panel">), then the obstacles, <g class="tree"> per level,
// <g class="path-poses">, the trace (<polyline class="trace">) and <g class="ends"> (start, goal).
#include <string>
#include <vector>

#include "engine/core/model.hpp"
#include "tools/common/trees_json.hpp"

namespace qs::cli {

// The picture for `path` (full-space configurations back to back, or none) and `trees` (a trees
// file's, or none).
[[nodiscard]] std::string render_svg(const Model& model, const std::vector<double>& path,
                                     const std::vector<TreeDrawing>& trees);

}  // namespace qs::cli
