#pragma once
// What the pictures frame (the viewer's initial camera and its "reset view", the SVG's views):
// the scene's content, not the world's bounds, which in the spatial snake's pipe are dominated by
// 4 m wall boxes far from the robot. The rule:
//   R = the world box of the full robot's bodies at the start, the goal and every animation state
//       of the path (kStatesPerSegment per segment, as the viewer plays it);
//   E = R grown along each axis by a quarter of its side along that axis, but at least by a
//       twentieth of its largest side (context around the robot, in proportion in every view);
//   content = R plus, for each obstacle, the part of its world box inside E.
// So the content never exceeds E: a wall beside the path shows only its part near the robot, and
// a wall far from it none. Boxes are axis aligned (a rotated shape's box encloses it).
#include <vector>

#include "engine/core/model.hpp"

namespace qs::cli {

struct Aabb {
    Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};  // empty until something is added

    [[nodiscard]] bool empty() const { return lo.x > hi.x || lo.y > hi.y || lo.z > hi.z; }
    void add(const Aabb& b);
};

// The box of the rule above for `path` (full-space configurations back to back; may be empty).
[[nodiscard]] Aabb content_box(const Model& model, const std::vector<double>& path);

// The world box of one body of the model at its world pose.
[[nodiscard]] Aabb body_box(const Model& model, std::size_t body, const Pose& pose);

}  // namespace qs::cli
