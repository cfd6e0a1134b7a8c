#include "engine/collision/grown_model.hpp"

#include <algorithm>

namespace qs {

Model grown(const Model& model, double by) {
    Model g = model;
    const auto r = [by](double v) { return std::max(0.0, v + by); };
    const auto h = [&r](Vec3 v) { return Vec3{r(v.x), r(v.y), r(v.z)}; };
    for (auto& v : g.obstacles.box_half) v = h(v);
    for (auto& v : g.obstacles.sphere_radius) v = r(v);
    for (auto& v : g.obstacles.capsule_radius) v = r(v);
    for (std::size_t i = 0; i < g.bodies.size(); ++i) {
        // A capsule's half length (half.x) is its segment's, not part of its offset.
        if (g.bodies.kind[i] == ShapeKind::Box) g.bodies.half[i] = h(g.bodies.half[i]);
        else g.bodies.radius[i] = r(g.bodies.radius[i]);
    }
    return g;
}

}  // namespace qs
