#include "engine/collision/shape_distance.hpp"

#include <algorithm>
#include <cmath>

namespace qs::np {
namespace {

[[nodiscard]] double radius_of(const Shape& s) { return s.kind == ShapeKind::Box ? 0.0 : s.radius; }

// The squared distance from the segment [a, b] (world) to the box.
[[nodiscard]] double segment_box(Vec3 a, Vec3 b, const Shape& box) {
    return local_segment_box_sq<false>(to_local(box.pose, a), to_local(box.pose, b), box.half, 0);
}

// The smallest squared distance from an edge of box `e` to box `o`.
[[nodiscard]] double edges_to_box(const Shape& e, const Shape& o) {
    const Vec3 ax[3] = {e.half.x * column(e.pose.rot, 0), e.half.y * column(e.pose.rot, 1),
                        e.half.z * column(e.pose.rot, 2)};
    double best = INFINITY;
    for (int i = 0; i < 3; ++i) {
        const Vec3 u = ax[(i + 1) % 3], v = ax[(i + 2) % 3];
        for (const double su : {-1.0, 1.0})
            for (const double sv : {-1.0, 1.0}) {
                const Vec3 mid = e.pose.pos + su * u + sv * v;
                best = std::min(best, segment_box(mid - ax[i], mid + ax[i], o));
            }
    }
    return best;
}

}  // namespace

CoreDistance core_distance(const Shape& s, const Shape& o) {
    CoreDistance d;
    d.radii = radius_of(s) + radius_of(o);
    const bool sb = s.kind == ShapeKind::Box, ob = o.kind == ShapeKind::Box;
    if (sb && ob) {
        d.squared = box_box(s.pose, s.half, o.pose, o.half) ? 0.0 : std::min(edges_to_box(s, o), edges_to_box(o, s));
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
