#include "engine/collision/shape_distance.hpp"

#include <algorithm>
#include <cmath>

namespace qs::np {
namespace {

// The squared distance from the segment [a, b] (world) to the box.
[[nodiscard]] double segment_box(Vec3 a, Vec3 b, const Shape& box) {
    return local_segment_box_sq<false>(to_local(box.pose, a), to_local(box.pose, b), box.half, 0);
}

// min(best, the smallest squared distance from an edge of box `e` to box `o`). An edge whose
// midpoint lies farther from the box than the best distance plus its half length cannot be
// nearer (every point of it is within the half length of the midpoint), so it is skipped.
[[nodiscard]] double edges_to_box(const Shape& e, const Shape& o, double best) {
    const Vec3 ax[3] = {e.half.x * column(e.pose.rot, 0), e.half.y * column(e.pose.rot, 1),
                        e.half.z * column(e.pose.rot, 2)};
    const double half[3] = {e.half.x, e.half.y, e.half.z};
    for (int i = 0; i < 3; ++i) {
        const Vec3 u = ax[(i + 1) % 3], v = ax[(i + 2) % 3];
        for (const double su : {-1.0, 1.0})
            for (const double sv : {-1.0, 1.0}) {
                const Vec3 mid = e.pose.pos + su * u + sv * v;
                const double reach = std::sqrt(best) + half[i];
                if (point_box_sq(mid, o.pose, o.half) >= reach * reach * kSlack) continue;
                best = std::min(best, segment_box(mid - ax[i], mid + ax[i], o));
            }
    }
    return best;
}

// A lower bound on the distance between two boxes: the largest gap between their projections
// onto the 15 axes of the separating-axis test (the two face sets and the edge cross products),
// each projection's gap divided by its axis' length; <= 0 when no axis separates them. Any unit
// direction's gap bounds the distance from below (both boxes' points project into their
// intervals, and projection does not lengthen), so the largest does too.
[[nodiscard]] double box_box_gap(const Shape& a, const Shape& b) {
    const Vec3 ua[3] = {column(a.pose.rot, 0), column(a.pose.rot, 1), column(a.pose.rot, 2)};
    const Vec3 ub[3] = {column(b.pose.rot, 0), column(b.pose.rot, 1), column(b.pose.rot, 2)};
    const double ha[3] = {a.half.x, a.half.y, a.half.z}, hb[3] = {b.half.x, b.half.y, b.half.z};
    const Vec3 t = b.pose.pos - a.pose.pos;
    double best = -INFINITY;
    const auto axis = [&](Vec3 l) {
        const double len = norm(l);
        if (!(len > 1e-9)) return;  // a near-parallel edge pair: its cross product has no direction
        double ra = 0, rb = 0;
        for (int i = 0; i < 3; ++i) {
            ra += ha[i] * std::fabs(dot(ua[i], l));
            rb += hb[i] * std::fabs(dot(ub[i], l));
        }
        best = std::max(best, (std::fabs(dot(t, l)) - ra - rb) / len);
    };
    for (int i = 0; i < 3; ++i) axis(ua[i]);
    for (int i = 0; i < 3; ++i) axis(ub[i]);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) axis(cross(ua[i], ub[j]));
    return best;
}

}  // namespace

CoreDistance core_distance(const Shape& s, const Shape& o, double limit_sq) {
    CoreDistance d;
    d.radii = core_radius(s) + core_radius(o);
    const bool sb = s.kind == ShapeKind::Box, ob = o.kind == ShapeKind::Box;
    if (sb && ob) {
        // The gap first: when it already reaches the limit, nothing below the limit is there.
        const double gap = box_box_gap(s, o);
        if (gap > 0 && gap * gap >= limit_sq) d.squared = gap * gap;
        else d.squared = box_box(s.pose, s.half, o.pose, o.half) ? 0.0 : edges_to_box(o, s, edges_to_box(s, o, limit_sq));
    } else if (sb) {
        d.squared = segment_box(o.a, o.b, s);
    } else if (ob) {
        d.squared = segment_box(s.a, s.b, o);
    } else if (s.kind == ShapeKind::Sphere && o.kind == ShapeKind::Sphere) {
        d.squared = dot(s.a - o.a, s.a - o.a);
    } else if (s.kind == ShapeKind::Sphere) {
        d.squared = point_segment_sq(s.a, o.a, o.b);
    } else if (o.kind == ShapeKind::Sphere) {
        d.squared = point_segment_sq(o.a, s.a, s.b);
    } else {
        d.squared = segment_segment_sq(s.a, s.b, o.a, o.b);
    }
    return d;
}

double shape_distance(const Shape& s, const Shape& o) {
    const CoreDistance d = core_distance(s, o);
    return std::max(0.0, std::sqrt(std::max(0.0, d.squared)) - d.radii);
}

double bounding_radius(const Shape& s) {
    switch (s.kind) {
        case ShapeKind::Box: return std::sqrt(dot(s.half, s.half));
        case ShapeKind::Sphere: return s.radius;
        case ShapeKind::Capsule: return s.half.x + s.radius;
    }
    return 0;
}

}  // namespace qs::np
