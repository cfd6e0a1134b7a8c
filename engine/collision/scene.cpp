#include "engine/collision/scene.hpp"

#include <algorithm>

namespace qs {

// A body's obstacle candidates: up to kLinearObstacles a short-circuit scan over the SoA boxes
// (most fail on x already); up to kMaskObstacles per-axis bit masks (beyond a few obstacles a
// scan is most of the query); beyond, in space, NearCells (init_near: fewer instructions than the
// grid on the scalar path, and the lane path can take the scene), in a plane or when the cells
// would be too many, the grid (two-word masks give looser candidate sets than the grid).
CollisionScene::CollisionScene(const Model& m) {
    std::vector<Aabb> boxes;
    init_obstacles(m, boxes);
    init_robot(m);
    if (broad == BroadPhase::Cells) {
        init_near(m, boxes);
        if (near_cells.empty()) broad = BroadPhase::Grid;
    }
    if (broad == BroadPhase::Grid) grid = Grid(boxes, m.world == WorldKind::Plane);
    init_pairs(m);
    init_first_link(m);
}

void CollisionScene::init_obstacles(const Model& m, std::vector<Aabb>& boxes) {
    const Obstacles& o = m.obstacles;
    obstacles.reserve(o.size());
    for (std::size_t i = 0; i < o.box_pose.size(); ++i)
        obstacles.push_back(np::make_shape(ShapeKind::Box, o.box_pose[i], o.box_half[i], 0));
    for (std::size_t i = 0; i < o.sphere_center.size(); ++i) {
        Pose p;
        p.pos = o.sphere_center[i];
        obstacles.push_back(np::make_shape(ShapeKind::Sphere, p, {}, o.sphere_radius[i]));
    }
    for (std::size_t i = 0; i < o.capsule_pose.size(); ++i)
        obstacles.push_back(np::make_shape(ShapeKind::Capsule, o.capsule_pose[i],
                                           {o.capsule_half_length[i], 0, 0}, o.capsule_radius[i]));
    boxes.resize(obstacles.size());
    for (std::size_t i = 0; i < obstacles.size(); ++i) {
        boxes[i] = bounds(obstacles[i]);
        olx.push_back(boxes[i].lo.x);
        oly.push_back(boxes[i].lo.y);
        olz.push_back(boxes[i].lo.z);
        ohx.push_back(boxes[i].hi.x);
        ohy.push_back(boxes[i].hi.y);
        ohz.push_back(boxes[i].hi.z);
    }
    for (const np::Shape& ob : obstacles) {
        const double* r = ob.pose.rot.m;
        aligned.push_back(ob.kind == ShapeKind::Box && r[0] == 1 && r[1] == 0 && r[3] == 0 && r[4] == 1);
        box_outer.push_back(np::box_outer_radius(ob.half));
        box_inner.push_back(np::box_inner_radius(ob.half));
    }
    ball = obstacles.size() <= kBallObstacles;
    planar = m.world == WorldKind::Plane;
    for (const np::Shape& ob : obstacles)
        planar = planar && (ob.kind == ShapeKind::Box ? flat(ob.pose) : ob.a.z == 0 && ob.b.z == 0);
    // Cells are for space; a plane scene past the masks takes the grid.
    broad = obstacles.size() <= kLinearObstacles ? BroadPhase::Scan
          : obstacles.size() <= kMaskObstacles   ? BroadPhase::Masks
          : planar                               ? BroadPhase::Grid
                                                 : BroadPhase::Cells;
    if (broad == BroadPhase::Masks) masks = AxisMasks(boxes, planar ? 2 : 3);
}

void CollisionScene::init_robot(const Model& m) {
    steps = link_steps(m.chain);
    const Bodies& b = m.bodies;
    body.resize(b.size());
    body_centre_radius.resize(b.size());
    local = b.local;
    local_a.resize(b.size());
    local_b.resize(b.size());
    std::vector<double> extent(b.size());
    for (std::size_t i = 0; i < b.size(); ++i) {
        // Fixed per body: kind, extents, radius; and the link-frame end points.
        body[i] = np::make_shape(b.kind[i], b.local[i], b.half[i], b.radius[i]);
        local_a[i] = body[i].a;
        local_b[i] = body[i].b;
        sparse_a.push_back(sparsity(local_a[i]));
        sparse_b.push_back(sparsity(local_b[i]));
        extent[i] = b.kind[i] == ShapeKind::Box ? norm(b.local[i].pos) + norm(b.half[i])
                                                : std::max(norm(local_a[i]), norm(local_b[i])) + b.radius[i];
    }
    planar_fk = planar;  // the planar reach test also relies on every obstacle spanning z = 0
    for (const LinkStep& st : steps) planar_fk = planar_fk && flat(st.next) && (st.axis == -1 || st.axis == 2);
    for (std::size_t i = 0; i < b.size(); ++i)
        planar_fk = planar_fk && b.kind[i] != ShapeKind::Box && local_a[i].z == 0 && local_b[i].z == 0;
    for (const Level& l : m.levels) {
        const bool spatial_base = l.base == BaseMode::R3 || l.base == BaseMode::SE3;
        level_planar.push_back(!planar_fk || spatial_base ? Planar::Never
                               : l.base == BaseMode::None ? Planar::IfFlatBase
                                                          : Planar::Always);
        level_joint_offset.push_back(static_cast<std::uint8_t>(joint_offset(l.base)));
        std::vector<double> r(std::size_t{l.links} + 1, -1.0);
        for (std::uint32_t i = l.body_begin; i < l.body_end; ++i)
            r[b.frame[i]] = std::max(r[b.frame[i]], extent[i]);
        for (std::size_t j = l.links; j-- > 0;)
            if (r[j + 1] >= 0) r[j] = std::max(r[j], norm(steps[j].next.pos) + r[j + 1]);
        // Rounding in the bound and in the kinematics must not let a touching pair through.
        for (double& v : r)
            if (v >= 0) v = v * (1 + 1e-9) + 1e-12;
        reach.push_back(std::move(r));
    }
}

}  // namespace qs
