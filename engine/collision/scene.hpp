#pragma once
// The native checker's scene: what it derives from the model once, when it is built, and then
// only reads. The obstacles as shapes and as boxes in structure-of-arrays form, the broad phase
// chosen for their number, the robot's link steps and link-frame bodies, each level's reach table
// and planar mode, the self pairs left after the proofs of "apart" and the fixed base's first-link
// table. The scalar query (scalar_query.hpp) and the lane model (lane_model.hpp) both read it;
// neither changes it. It points at the model's self pairs when no pair was proven apart, so it
// is neither copied nor moved (the checker holds it behind a pointer).
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "engine/collision/broadphase.hpp"
#include "engine/collision/narrowphase.hpp"
#include "engine/core/kinematics.hpp"
#include "engine/core/model.hpp"

namespace qs {

// How a body's obstacle candidates are found, by the number of obstacles (scene.cpp says why):
// a scan over every box, per-axis bit masks, the NearCells of the body's ball centre (space), or
// the grid (a plane, or cells that would be too many).
enum class BroadPhase : std::uint8_t { Scan, Masks, Cells, Grid };

// Up to this many obstacles: BroadPhase::Scan; up to kMaskObstacles: Masks.
constexpr std::size_t kLinearObstacles = 8;
constexpr std::size_t kMaskObstacles = 64;
// At most this many: the reach-ball test (a scan over every obstacle box per test).
constexpr std::size_t kBallObstacles = 24;
// At most this many NearCells classes of body ball radius (init_near).
constexpr std::size_t kNearClasses = 4;

// Per level: whether it takes the planar path (planar_path).
enum class Planar : std::uint8_t { Never, Always, IfFlatBase };

// A fixed base's first link, per level (first_link.cpp): the cells of its joint's range in which
// an end point of one of the link's bodies certainly lies inside an obstacle box or within the
// body's radius of it. Each such configuration collides, and the exact tests would say so too.
struct FirstLink {
    std::uint32_t cells = 0;  // 0: no table for this level
    std::int16_t coordinate = -1;
    double lo = 0, cells_per_unit = 0, cell_count = 0;
    double base[6] = {};  // the base pose it holds for: rotation m0, m1, m3, m4, position x, y
    std::vector<std::uint8_t> hit;
};

struct CollisionScene {
    explicit CollisionScene(const Model& m);
    CollisionScene(const CollisionScene&) = delete;
    CollisionScene& operator=(const CollisionScene&) = delete;

    // Obstacles: boxes, then spheres, then capsules (Contact numbering).
    std::vector<np::Shape> obstacles;
    std::vector<double> olx, oly, olz, ohx, ohy, ohz;  // their boxes, SoA
    std::vector<std::uint8_t> aligned;  // per obstacle: a box whose rotation is the identity
    std::vector<double> box_outer, box_inner;  // per obstacle box: np::box_outer_radius, box_inner_radius
    BroadPhase broad = BroadPhase::Scan;
    AxisMasks masks;  // BroadPhase::Masks
    Grid grid;        // BroadPhase::Grid
    // BroadPhase::Cells: each body's obstacles from the one cell of its bounding ball's centre.
    // One NearCells per class of ball radius (init_near), all on the same grid: a small body's
    // cells list fewer obstacles than the largest body's.
    std::vector<NearCells> near_cells;
    std::vector<double> body_centre_radius;     // per body: that ball's radius about centre()
    std::vector<std::uint8_t> body_near_class;  // per body: its NearCells in near_cells
    bool ball = false;       // few enough obstacles for the reach-ball test
    bool planar = false;     // a plane world whose geometry is verified to lie at z = 0
    bool planar_fk = false;  // and a chain that stays in it, with disk and capsule bodies only

    // The robot.
    std::vector<LinkStep> steps;
    std::vector<np::Shape> body;         // per body: kind, extents, radius (unplaced)
    std::vector<Pose> local;             // body frames in their link frames
    std::vector<Vec3> local_a, local_b;  // capsule ends / sphere centre in the link frame
    std::vector<std::int8_t> sparse_a, sparse_b;  // their sparsity (kinematics.hpp)
    // reach[level][j]: an upper bound on the distance from frame j's origin to any point of the
    // level's bodies on frames >= j (negative: there are none). If the ball of that radius
    // misses every obstacle box, no later body can hit an obstacle.
    std::vector<std::vector<double>> reach;
    std::vector<Planar> level_planar;
    std::vector<std::uint8_t> level_joint_offset;  // where a level's joint coordinates start

    // The self pairs the checker tests: Model::self_pairs less those proven apart for every joint
    // angle within the limits (init_pairs), level l's at [pairs_begin[l], pairs_end[l]) of
    // *tested_pairs (`pairs`, or the model's own when none was proven).
    SelfPairs pairs;
    const SelfPairs* tested_pairs = nullptr;
    std::vector<std::uint32_t> pairs_begin, pairs_end;

    std::vector<FirstLink> first_link;  // per level

private:
    void init_obstacles(const Model& m, std::vector<Aabb>& boxes);
    void init_robot(const Model& m);
    void init_near(const Model& m, const std::vector<Aabb>& boxes);  // scene_near.cpp
    void init_pairs(const Model& m);                                 // scene_pairs.cpp
    void init_first_link(const Model& m);                            // first_link.cpp
};

// The world box of a placed shape.
[[gnu::always_inline]] inline Aabb bounds(const np::Shape& s) {
    if (s.kind == ShapeKind::Box) {
        const double* m = s.pose.rot.m;
        const Vec3 h = s.half;
        const Vec3 e{std::fabs(m[0]) * h.x + std::fabs(m[1]) * h.y + std::fabs(m[2]) * h.z,
                     std::fabs(m[3]) * h.x + std::fabs(m[4]) * h.y + std::fabs(m[5]) * h.z,
                     std::fabs(m[6]) * h.x + std::fabs(m[7]) * h.y + std::fabs(m[8]) * h.z};
        return {s.pose.pos - e, s.pose.pos + e};
    }
    const double r = s.radius;
    return {{std::min(s.a.x, s.b.x) - r, std::min(s.a.y, s.b.y) - r, std::min(s.a.z, s.b.z) - r},
            {std::max(s.a.x, s.b.x) + r, std::max(s.a.y, s.b.y) + r, std::max(s.a.z, s.b.z) + r}};
}

// The centre of a placed body's bounding ball (its radius: body_centre_radius): a capsule's
// segment midpoint, a sphere's or box's centre.
[[gnu::always_inline]] inline Vec3 centre(const np::Shape& s) {
    if (s.kind == ShapeKind::Box) return s.pose.pos;
    return {0.5 * (s.a.x + s.b.x), 0.5 * (s.a.y + s.b.y), 0.5 * (s.a.z + s.b.z)};
}

// A pose that keeps the plane z = 0 in place (a rotation about z, no z offset).
inline bool flat(const Pose& p) {
    const double* r = p.rot.m;
    // Exact comparisons with 0 in one branch: either zero's sign bit shifted out.
    std::uint64_t z[5];
    std::memcpy(&z[0], &p.pos.z, 8), std::memcpy(&z[1], &r[2], 8), std::memcpy(&z[2], &r[5], 8);
    std::memcpy(&z[3], &r[6], 8), std::memcpy(&z[4], &r[7], 8);
    return ((z[0] | z[1] | z[2] | z[3] | z[4]) << 1) == 0 && r[8] == 1;
}

// Whether the level takes the planar path (the fixed base pose is read per call: callers may
// move it between queries).
inline bool planar_path(const CollisionScene& sc, const Model& m, std::size_t level_index) {
    const Planar p = sc.level_planar[level_index];
    return p == Planar::Always || (p == Planar::IfFlatBase && flat(m.chain.base_pose));
}

// Body shape s against obstacle k. In a planar scene a capsule or disk against a box (all at
// z = 0, boxes turned about z) takes the 2D test, which computes the same numbers as the 3D one
// without the terms that are exactly zero there.
[[gnu::always_inline]] inline bool obstacle_overlap(const CollisionScene& sc, const np::Shape& s, std::size_t k) {
    const np::Shape& o = sc.obstacles[k];
    if (sc.planar && s.kind != ShapeKind::Box && o.kind == ShapeKind::Box && s.a.z == 0 && s.b.z == 0)
        return sc.aligned[k] ? np::segment_box_within_planar<true>(s.a, s.b, o.pose, o.half, s.radius)
                             : np::segment_box_within_planar(s.a, s.b, o.pose, o.half, s.radius);
    if (o.kind == ShapeKind::Box && s.kind != ShapeKind::Box)
        return np::segment_box_within_radii(s.a, s.b, o.pose, o.half, s.radius, sc.box_outer[k], sc.box_inner[k]);
    return np::overlap(s, o);
}

// Whether the first-link table of the level says that q collides (first_link.cpp).
[[gnu::always_inline]] inline bool first_link_hit(const CollisionScene& sc, const Model& m, std::size_t level_index,
                                                  const double* joints) {
    const FirstLink& fl = sc.first_link[level_index];
    if (!fl.cells) return false;
    const double t = (joints[fl.coordinate] - fl.lo) * fl.cells_per_unit;
    if (!(t >= 0 && t < fl.cell_count) || !fl.hit[static_cast<std::size_t>(t)]) return false;
    // Callers may move the fixed base between queries: the table holds for the one it was built for.
    const Pose& p = m.chain.base_pose;
    return p.rot.m[0] == fl.base[0] && p.rot.m[1] == fl.base[1] && p.rot.m[3] == fl.base[2] &&
           p.rot.m[4] == fl.base[3] && p.pos.x == fl.base[4] && p.pos.y == fl.base[5];
}

}  // namespace qs
