#include <algorithm>
#include <functional>

#include "engine/collision/scene.hpp"

namespace qs {

namespace {

// NearCells: cell side per body ball radius, and at most this many cells.
constexpr double kNearCellPerRadius = 0.5;
constexpr std::size_t kNearMaxCells = std::size_t{1} << 17;

}  // namespace

// The NearCells of a spatial scene past the masks. Each one's radius bounds the balls of
// its class of bodies with a margin (rounding in the placed shapes and in the exact tests,
// ~1e-15 here, must not make an obstacle left out of a cell one the exact test would call
// touching); the classes are the largest distinct ball radii (kNearClasses of them),
// a body in the least class at or above its own. They share one grid, whose region is
// where the centres can be: each level's base positions grown by the level's reach, cut to
// the obstacles grown by the largest radius (farther out a cell would list nothing).
void CollisionScene::init_near(const Model& m, const std::vector<Aabb>& boxes) {
    const Bodies& b = m.bodies;
    double radius = 0;
    for (std::size_t i = 0; i < b.size(); ++i) {
        const double r = b.kind[i] == ShapeKind::Box ? norm(b.half[i])
                       : b.kind[i] == ShapeKind::Capsule ? 0.5 * norm(local_b[i] - local_a[i]) + b.radius[i]
                                                         : b.radius[i];
        body_centre_radius[i] = r;
        radius = std::max(radius, r);
    }
    if (boxes.empty() || b.size() == 0) return;
    std::vector<double> classes = body_centre_radius;  // descending, distinct
    std::sort(classes.begin(), classes.end(), std::greater<>());
    classes.erase(std::unique(classes.begin(), classes.end()), classes.end());
    if (classes.size() > kNearClasses) classes.resize(kNearClasses);
    body_near_class.assign(b.size(), 0);
    for (std::size_t i = 0; i < b.size(); ++i)
        while (body_near_class[i] + 1u < classes.size() && classes[body_near_class[i] + 1u] >= body_centre_radius[i])
            ++body_near_class[i];
    Aabb all = boxes[0];
    for (const Aabb& x : boxes)
        all = {{std::min(all.lo.x, x.lo.x), std::min(all.lo.y, x.lo.y), std::min(all.lo.z, x.lo.z)},
               {std::max(all.hi.x, x.hi.x), std::max(all.hi.y, x.hi.y), std::max(all.hi.z, x.hi.z)}};
    double scale = 1;
    for (const double v : {all.lo.x, all.lo.y, all.lo.z, all.hi.x, all.hi.y, all.hi.z}) scale = std::max(scale, std::fabs(v));
    const auto grown = [scale](double v) { return v * (1 + 1e-6) + 1e-6 * scale; };
    const double r = grown(radius);
    const double cell = kNearCellPerRadius * radius;
    Aabb reach_box{{INFINITY, INFINITY, INFINITY}, {-INFINITY, -INFINITY, -INFINITY}};
    for (std::size_t li = 0; li < m.levels.size(); ++li) {
        const Level& l = m.levels[li];
        Vec3 lo = m.chain.base_pose.pos, hi = lo;
        if (l.base == BaseMode::R3 || l.base == BaseMode::SE3) {
            lo = {l.lower[0], l.lower[1], l.lower[2]}, hi = {l.upper[0], l.upper[1], l.upper[2]};
        } else if (l.base == BaseMode::R2 || l.base == BaseMode::SE2) {
            lo = {l.lower[0], l.lower[1], 0}, hi = {l.upper[0], l.upper[1], 0};
        }
        const double e = std::max(reach[li][0], 0.0) + cell;
        reach_box = {{std::min(reach_box.lo.x, lo.x - e), std::min(reach_box.lo.y, lo.y - e), std::min(reach_box.lo.z, lo.z - e)},
                     {std::max(reach_box.hi.x, hi.x + e), std::max(reach_box.hi.y, hi.y + e), std::max(reach_box.hi.z, hi.z + e)}};
    }
    const double g = r + cell;
    const Aabb region{{std::max(all.lo.x - g, reach_box.lo.x), std::max(all.lo.y - g, reach_box.lo.y), std::max(all.lo.z - g, reach_box.lo.z)},
                      {std::min(all.hi.x + g, reach_box.hi.x), std::min(all.hi.y + g, reach_box.hi.y), std::min(all.hi.z + g, reach_box.hi.z)}};
    for (const double c : classes) {
        near_cells.emplace_back(boxes, all, region, grown(c), cell, kNearMaxCells);
        if (near_cells.back().empty()) {  // every class has the same grid: all or none
            near_cells.clear();
            return;
        }
    }
}

}  // namespace qs
