#include "engine/collision/narrowphase.hpp"

namespace qs::np {

Shape make_shape(ShapeKind kind, const Pose& world, Vec3 half, double radius) {
    Shape s;
    s.kind = kind;
    s.pose = world;
    s.half = half;
    s.radius = radius;
    if (kind == ShapeKind::Capsule) {
        const Vec3 axis = half.x * column(world.rot, 0);
        s.a = world.pos - axis;
        s.b = world.pos + axis;
    } else {
        s.a = s.b = world.pos;
    }
    return s;
}

}  // namespace qs::np
