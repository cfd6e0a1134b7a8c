#pragma once
// Distances between the three primitives (engine/collision/narrowphase.hpp's shapes), in double
// precision: the exact value up to rounding. Each shape is a core (a point for a sphere, a
// segment for a capsule, the solid box for a box) grown by a radius (0 for a box), so
//   dist(S, O) = max(0, dist(core S, core O) - r_S - r_O).
// Core distances, squared:
// - point and segment pairs: narrowphase's closed forms;
// - a point or segment against a box: the segment in the box's frame, minimised piece by piece
//   (local_segment_box_sq, no iteration);
// - two boxes: 0 when they overlap (the separating-axis test), else the minimum over the twelve
//   edges of each against the other box. Why that is exact: for disjoint convex polytopes the set
//   of closest pairs (p in A, q in B) is a convex polygon (a point, a segment or a face pair's
//   overlap) whose extreme points have p on an edge of A or q on an edge of B; a closest pair
//   with p on an edge e of A is also a closest pair of e and B, so min over edges e of A of
//   dist(e, B) and over edges of B of dist(A, e) attains dist(A, B), and no term is below it.
#include "engine/collision/narrowphase.hpp"

namespace qs::np {

// The squared distance between the cores of s and o, and their radius sum. With `limit_sq`, any
// squared distance at or above it may be reported as some value >= limit_sq (the box-box case
// then skips the edges that cannot come nearer): exact below the limit.
struct CoreDistance {
    double squared = 0;
    double radii = 0;
};
[[nodiscard]] CoreDistance core_distance(const Shape& s, const Shape& o, double limit_sq = INFINITY);

// The radius a shape's core is grown by: 0 for a box.
[[nodiscard]] inline double core_radius(const Shape& s) { return s.kind == ShapeKind::Box ? 0.0 : s.radius; }

// The distance between two shapes (0 when they overlap or touch).
[[nodiscard]] double shape_distance(const Shape& s, const Shape& o);

// A ball around the shape: its centre and radius.
[[nodiscard]] double bounding_radius(const Shape& s);

}  // namespace qs::np
