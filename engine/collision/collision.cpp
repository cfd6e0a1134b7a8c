#include "engine/collision/collision.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <map>
#include <vector>

#include "engine/collision/broadphase.hpp"
#include "engine/collision/collision_lanes.hpp"
#include "engine/core/kinematics.hpp"
#include "engine/collision/narrowphase.hpp"
#include "engine/collision/self_pairs.hpp"

namespace qs {

// The lane units read shape kinds and base modes as plain bytes (collision_lanes.hpp).
static_assert(lanes::kBox == static_cast<std::uint8_t>(ShapeKind::Box) &&
              lanes::kSphere == static_cast<std::uint8_t>(ShapeKind::Sphere) &&
              lanes::kCapsule == static_cast<std::uint8_t>(ShapeKind::Capsule));
static_assert(lanes::kNone == static_cast<std::uint8_t>(BaseMode::None) &&
              lanes::kR2 == static_cast<std::uint8_t>(BaseMode::R2) &&
              lanes::kSE2 == static_cast<std::uint8_t>(BaseMode::SE2) &&
              lanes::kR3 == static_cast<std::uint8_t>(BaseMode::R3) &&
              lanes::kSE3 == static_cast<std::uint8_t>(BaseMode::SE3));

namespace {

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

// A body's obstacle candidates: up to kLinearObstacles a short-circuit scan over the SoA boxes
// (most fail on x already); up to kMaskObstacles per-axis bit masks (beyond a few obstacles a
// scan is most of the query); beyond, in space, NearCells (init_near: fewer instructions than the
// grid on the scalar path, and the lane path can take the scene), in a plane or when the cells
// would be too many, the grid (two-word masks give looser candidate sets than the grid). The
// measurements behind these choices: BENCHMARKS.md, "Collision throughput".
constexpr std::size_t kLinearObstacles = lanes::kLinearObstacles;
constexpr std::size_t kMaskObstacles = 64;
// At most this many: the reach-ball test (a scan over every obstacle box per test).
constexpr std::size_t kBallObstacles = 24;

constexpr std::uint32_t kNone = 0xffffffffu;

// Self pairs (init_pairs): the clearance a proof of "apart" must keep everywhere (far above the
// rounding of the kinematics and of the exact test), the boxes of joint angles one proof may
// split (the proofs that succeed on the bundled robots take far fewer), and the kinematic steps
// all proofs together may take.
constexpr double kApartTolerance = 1e-6;
constexpr std::size_t kApartNodes = 8192;
constexpr std::size_t kApartWork = std::size_t{1} << 21;

// NearCells (init_near): cell side per body ball radius, and at most this many cells.
constexpr double kNearCellPerRadius = 0.5;
constexpr std::size_t kNearMaxCells = std::size_t{1} << 17;

}  // namespace

struct NativeChecker::Impl {
    std::vector<np::Shape> obstacles;  // boxes, then spheres, then capsules (Contact numbering)
    Grid grid;
    AxisMasks masks;
    // Beyond the masks in space: each body's obstacles from the one cell of its bounding ball's
    // centre (NearCells); the grid stays for plane scenes and when the cells would be too many.
    // One NearCells per class of ball radius (init_near), all on the same grid: a small body's
    // cells list fewer obstacles than the largest body's.
    std::vector<NearCells> near_cells;  // empty: none
    std::vector<double> body_centre_radius;  // per body: that ball's radius about centre()
    std::vector<std::uint8_t> body_near_class;  // per body: its NearCells in near_cells
    bool linear = false;     // few obstacles: linear scan over the SoA boxes below
    bool use_masks = false;  // else up to kMaskObstacles: bit masks, not the grid
    bool ball = false;    // few enough obstacles for the reach-ball test
    bool planar = false;  // a plane world whose geometry is verified to lie at z = 0
    bool planar_fk = false;  // and a chain that stays in it, with disk and capsule bodies only
    // A planar frame: the rotation's upper 2x2 block (row major) and the origin's x, y.
    struct Frame2 {
        double m0, m1, m3, m4, x, y;
    };
    std::vector<Frame2> frames2;
    // The frame-0 reach test of a fixed base depends only on the base position: cached.
    Vec3 fixed_base_at{NAN, NAN, NAN};
    std::vector<std::int8_t> fixed_base_clear;  // per level: -1 unknown, 0 no, 1 yes
    // Obstacle boxes as structure of arrays, for the linear scan and the reach test.
    std::vector<double> olx, oly, olz, ohx, ohy, ohz;
    std::vector<std::uint8_t> aligned;  // per obstacle: a box whose rotation is the identity
    std::vector<double> box_outer, box_inner;  // per obstacle box: np::box_outer_radius, box_inner_radius
    // Scratch for one configuration, sized once for the largest level.
    Grid::Scratch grid_scratch;
    std::vector<Pose> frames;
    std::vector<LinkStep> steps;
    std::vector<np::Shape> body;  // world shapes, indexed by body number
    std::vector<Aabb> body_box;
    std::vector<Pose> local;          // body frames in their link frames
    std::vector<Vec3> local_a, local_b;  // capsule ends / sphere centre in the link frame
    std::vector<std::int8_t> sparse_a, sparse_b;  // their sparsity (kinematics.hpp)
    // reach[level][j]: an upper bound on the distance from frame j's origin to any point of the
    // level's bodies on frames >= j (negative: there are none). If the ball of that radius
    // misses every obstacle box, no later body can hit an obstacle.
    std::vector<std::vector<double>> reach;
    // The self pair that last ended a first_collision query, tried first: planning queries come
    // in runs of nearby configurations. It changes only the order of the tests, never the verdict.
    // (The same for obstacle hits cost more than it saved: the body had to be placed twice.)
    std::uint32_t last_pair = kNone;
    // The self pairs the checker tests: Model::self_pairs less those proven apart for every joint
    // angle within the limits (init_pairs), level l's at [pairs_begin[l], pairs_end[l]) of
    // *tested_pairs (`pairs`, or the model's own when none was proven).
    SelfPairs pairs;
    const SelfPairs* tested_pairs = nullptr;
    std::vector<std::uint32_t> pairs_begin, pairs_end;
    // Per level, read on every query: whether it takes the planar path (planar_path) and where
    // its joint coordinates start (joint_offset).
    enum class Planar : std::uint8_t { Never, Always, IfFlatBase };
    std::vector<Planar> level_planar;
    std::vector<std::uint8_t> level_joint_offset;
    // A fixed base's first link, per level (init_first_link): the cells of its joint's range in
    // which an end point of one of the link's bodies certainly lies inside an obstacle box or
    // within the body's radius of it. Each such configuration collides, and the exact tests
    // would say so too (see init_first_link).
    struct FirstLink {
        std::uint32_t cells = 0;  // 0: no table for this level
        std::int16_t coordinate = -1;
        double lo = 0, cells_per_unit = 0, cell_count = 0;
        double base[6] = {};  // the base pose it holds for: rotation m0, m1, m3, m4, position x, y
        std::vector<std::uint8_t> hit;
    };
    std::vector<FirstLink> first_link;

    // The lane path (collision_lanes.hpp): the model in plain form, its scratch, the entry point.
    lanes::Model lane_model{};
    std::vector<lanes::Step> lane_steps;
    std::vector<lanes::Body> lane_bodies;
    std::vector<lanes::Obstacle> lane_obstacles;
    std::vector<double> lane_store;
    double* lane_scratch = nullptr;  // 64-byte aligned into lane_store
    std::vector<double> lane_box_store;  // lanes::Model::boxes, 64-byte aligned inside
    std::vector<double> lane_box4_store;  // lanes::Near::box4, 64-byte aligned inside
    // Per class, near_cells' items with each cell's list ordered by the signed distance of its
    // obstacles from the cell's centre, nearest first (lanes::Near::Lists::items): a lane that
    // collides meets its obstacle sooner. Only which obstacle is tried first changes.
    std::vector<std::vector<std::uint16_t>> lane_near_items;
    std::vector<std::uint8_t> lane_level_ok;  // per level: the lane path can take it
    // Per level, a lanes::Query with everything but the batch filled in, so that a call of a few
    // configurations does not pay for its set-up.
    std::vector<lanes::Query> lane_query;
    std::vector<std::vector<std::uint32_t>> lane_pair_scratch;  // per level: lanes::Query::pair_scratch
    std::vector<std::uint32_t> lane_pending_index;  // lanes::Query::pending_index
    // Per level, how often a batch's first configuration collides (fixed point, 4096 = always,
    // a moving average over ~16 batches). When it mostly does (the planar arms: 99.9% of
    // uniform samples collide, nearly all at the first configuration), that configuration goes
    // through the scalar path alone: the lane path would fill W lanes to use one. Only the
    // path changes, never a verdict.
    std::vector<std::int32_t> first_hit_rate;
    SimdIsa isa = SimdIsa::Scalar, every_isa = SimdIsa::Scalar;  // first_collision's, collisions()'
    std::int64_t (*lane_first)(const lanes::Model&, const lanes::Query&) = nullptr;
    std::size_t (*lane_all)(const lanes::Model&, const lanes::Query&, std::uint8_t*) = nullptr;  // collisions()

    explicit Impl(const Model& m) {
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
        std::vector<Aabb> boxes(obstacles.size());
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
        linear = obstacles.size() <= kLinearObstacles;
        use_masks = !linear && obstacles.size() <= kMaskObstacles;
        ball = obstacles.size() <= kBallObstacles;
        planar = m.world == WorldKind::Plane;
        for (const np::Shape& ob : obstacles)
            planar = planar && (ob.kind == ShapeKind::Box ? flat(ob.pose) : ob.a.z == 0 && ob.b.z == 0);
        if (use_masks) masks = AxisMasks(boxes, planar ? 2 : 3);
        fixed_base_clear.assign(m.levels.size(), -1);
        ball_stats.assign(m.levels.size(), {});
        frames2.resize(m.chain.links() + 1);
        if (!linear && !use_masks) {
            grid = Grid(boxes, m.world == WorldKind::Plane);
            grid_scratch = grid.make_scratch();
        }
        body_centre_radius.resize(m.bodies.size());
        frames.resize(m.chain.links() + 1);
        steps = link_steps(m.chain);
        const Bodies& b = m.bodies;
        body.resize(b.size());
        body_box.resize(b.size());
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
        if (!linear && !use_masks && !planar) init_near(m, boxes);
        init_pairs(m);
        init_first_link(m);
        init_lanes(m);
    }

    // `pairs`: each level's self pairs but those that prove_apart (self_pairs.hpp) shows can
    // never touch within the joint limits (configurations beyond them are outside the model; the
    // planner's samples, steps and shortcuts stay within). On spatial_snake.qs it takes all six
    // of the full robot's. The proofs share a budget of kinematic steps (long chains have many pairs, each over many
    // links); past it the pairs stay. With none proven, the model's own pairs are used, uncopied.
    void init_pairs(const Model& m) {
        std::map<std::pair<std::uint32_t, std::uint32_t>, bool> apart;  // levels share pairs
        std::size_t work = 0;
        bool any = false;
        const auto proven = [&](std::uint32_t a, std::uint32_t b) {
            if (const auto at = apart.find({a, b}); at != apart.end()) return at->second;
            if (work >= kApartWork) return false;
            const std::size_t fa = m.bodies.frame[a], fb = m.bodies.frame[b];
            const std::size_t span = std::max<std::size_t>(1, fa > fb ? fa - fb : fb - fa);
            const ApartProof p = prove_apart(m, steps, a, b, kApartTolerance, std::min(kApartNodes, (kApartWork - work) / span + 1));
            work += p.nodes * span;
            any = any || p.apart;
            return apart[{a, b}] = p.apart;
        };
        std::vector<std::uint8_t> keep(m.self_pairs.a.size(), 1);
        for (const Level& l : m.levels)
            for (std::uint32_t k = l.pair_begin; k < l.pair_end; ++k) keep[k] = !proven(m.self_pairs.a[k], m.self_pairs.b[k]);
        if (!any) {
            tested_pairs = &m.self_pairs;
            for (const Level& l : m.levels) pairs_begin.push_back(l.pair_begin), pairs_end.push_back(l.pair_end);
            return;
        }
        for (const Level& l : m.levels) {
            pairs_begin.push_back(static_cast<std::uint32_t>(pairs.a.size()));
            for (std::uint32_t k = l.pair_begin; k < l.pair_end; ++k)
                if (keep[k]) pairs.a.push_back(m.self_pairs.a[k]), pairs.b.push_back(m.self_pairs.b[k]);
            pairs_end.push_back(static_cast<std::uint32_t>(pairs.a.size()));
        }
        tested_pairs = &pairs;
    }

    // The centre of body i's bounding ball (its radius: body_centre_radius): a capsule's segment
    // midpoint, a sphere's or box's centre.
    [[gnu::always_inline]] Vec3 centre(const np::Shape& s) const {
        if (s.kind == ShapeKind::Box) return s.pose.pos;
        return {0.5 * (s.a.x + s.b.x), 0.5 * (s.a.y + s.b.y), 0.5 * (s.a.z + s.b.z)};
    }

    // The NearCells of a spatial scene past the masks. Each one's radius bounds the balls of
    // its class of bodies with a margin (rounding in the placed shapes and in the exact tests,
    // ~1e-15 here, must not make an obstacle left out of a cell one the exact test would call
    // touching); the classes are the largest distinct ball radii (lanes::kNearClasses of them),
    // a body in the least class at or above its own. They share one grid, whose region is
    // where the centres can be: each level's base positions grown by the level's reach, cut to
    // the obstacles grown by the largest radius (farther out a cell would list nothing).
    void init_near(const Model& m, const std::vector<Aabb>& boxes) {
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
        if (classes.size() > lanes::kNearClasses) classes.resize(lanes::kNearClasses);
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

    // Why a cell's verdict is certain: frame 1 of a fixed planar base is B N R(theta) with its
    // origin fixed (B the base pose's 2x2 block, N the base step's, R the joint's rotation), so
    // within a cell of width h a body end point at distance |v| from that origin moves at most
    // |BN| |v| 0.51 h (0.51: a q that rounding puts in a neighbouring cell is still covered;
    // 1.5 more for the box frame). An end point that stays, by that much plus 1e-9 (the
    // kinematics' rounding is ~1e-15 here), inside an obstacle box or within the body's radius
    // of it does so for every q of the cell in the checker's own arithmetic: there the box test
    // passes, segment_box_within_planar's slab test cannot separate (the point is within
    // (half + radius) * kSlack on each axis) and its end point test returns true (the computed
    // distance is below the radius), whatever the order of the obstacles. So the table never
    // claims a collision that the exact path would not find.
    void init_first_link(const Model& m) {
        first_link.assign(m.levels.size(), FirstLink{});
        if (!planar_fk || steps.empty() || obstacles.empty()) return;
        const LinkStep& st = steps[0];
        const Pose& t = m.chain.base_pose;
        if (st.axis != 2 || st.coordinate < 0 || !flat(t)) return;
        const double b[4] = {t.rot.m[0], t.rot.m[1], t.rot.m[3], t.rot.m[4]};
        double n[4] = {1, 0, 0, 1};
        if (st.next_rotates) n[0] = st.next.rot.m[0], n[1] = st.next.rot.m[1], n[2] = st.next.rot.m[3], n[3] = st.next.rot.m[4];
        const double bn[4] = {b[0] * n[0] + b[1] * n[2], b[0] * n[1] + b[1] * n[3], b[2] * n[0] + b[3] * n[2],
                              b[2] * n[1] + b[3] * n[3]};
        const double ox = b[0] * st.next.pos.x + b[1] * st.next.pos.y + t.pos.x;
        const double oy = b[2] * st.next.pos.x + b[3] * st.next.pos.y + t.pos.y;
        const double gain = std::sqrt(bn[0] * bn[0] + bn[1] * bn[1] + bn[2] * bn[2] + bn[3] * bn[3]);
        constexpr std::uint32_t kCells = 4096;
        for (std::size_t li = 0; li < m.levels.size(); ++li) {
            const Level& l = m.levels[li];
            const auto j = static_cast<std::size_t>(st.coordinate);
            if (l.base != BaseMode::None || l.links < 1 || j >= l.lower.size() || j >= l.upper.size()) continue;
            const double lo = l.lower[j], hi = l.upper[j];
            if (!(std::isfinite(lo) && std::isfinite(hi) && hi > lo)) continue;
            FirstLink fl;
            fl.cells = kCells;
            fl.coordinate = st.coordinate;
            fl.lo = lo;
            fl.cells_per_unit = kCells / (hi - lo);
            fl.cell_count = kCells;
            std::copy(b, b + 4, fl.base);
            fl.base[4] = t.pos.x, fl.base[5] = t.pos.y;
            fl.hit.assign(kCells, 0);
            // Only boxes within the link-1 bodies' reach can hold a marked cell (the
            // construction stays cheap among thousands of obstacles; leaving one out can only
            // mark fewer cells).
            double reach1 = -1;
            for (std::uint32_t i = l.body_begin; i < l.body_end; ++i)
                if (m.bodies.frame[i] == 1)
                    reach1 = std::max(reach1, gain * std::max(std::hypot(local_a[i].x, local_a[i].y),
                                                              std::hypot(local_b[i].x, local_b[i].y)) + body[i].radius);
            std::vector<std::size_t> near;
            for (std::size_t k = 0; k < obstacles.size(); ++k) {
                const double dx = std::max({olx[k] - ox, ox - ohx[k], 0.0}), dy = std::max({oly[k] - oy, oy - ohy[k], 0.0});
                if (obstacles[k].kind == ShapeKind::Box && std::hypot(dx, dy) <= reach1 + 1e-6) near.push_back(k);
            }
            if (near.empty()) continue;
            const double h = (hi - lo) / kCells;
            bool any = false;
            for (std::uint32_t c = 0; c < kCells; ++c) {
                const double theta = st.sign * (lo + (c + 0.5) * h);
                const double cs = std::cos(theta), sn = std::sin(theta);
                const double m1[4] = {bn[0] * cs + bn[1] * sn, bn[1] * cs - bn[0] * sn, bn[2] * cs + bn[3] * sn,
                                      bn[3] * cs - bn[2] * sn};
                for (std::uint32_t i = l.body_begin; i < l.body_end && !fl.hit[c]; ++i) {
                    if (m.bodies.frame[i] != 1) continue;
                    const Vec3 ends[2] = {local_a[i], local_b[i]};
                    for (const Vec3& v : ends) {
                        const double px = m1[0] * v.x + m1[1] * v.y + ox, py = m1[2] * v.x + m1[3] * v.y + oy;
                        const double move = 1.5 * gain * std::hypot(v.x, v.y) * 0.51 * h;
                        for (const std::size_t k : near) {
                            const np::Shape& o = obstacles[k];
                            const double* r = o.pose.rot.m;
                            const double wx = px - o.pose.pos.x, wy = py - o.pose.pos.y;
                            const double lx = r[0] * wx + r[3] * wy, ly = r[1] * wx + r[4] * wy;
                            const double margin = move + 1e-9 * (1 + std::fabs(px) + std::fabs(py) + std::fabs(o.pose.pos.x) +
                                                                 std::fabs(o.pose.pos.y) + o.half.x + o.half.y);
                            const double ex = std::fabs(lx) - o.half.x, ey = std::fabs(ly) - o.half.y;
                            const double out = std::hypot(std::max(ex, 0.0), std::max(ey, 0.0));
                            if ((ex <= -margin && ey <= -margin) || out <= body[i].radius - margin) fl.hit[c] = 1;
                        }
                    }
                }
                any = any || fl.hit[c];
            }
            if (any) first_link[li] = std::move(fl);
        }
    }

    // Whether the first-link table of the level says that q collides (init_first_link).
    [[gnu::always_inline]] bool first_link_hit(const Model& m, std::size_t level_index, const double* joints) const {
        const FirstLink& fl = first_link[level_index];
        if (!fl.cells) return false;
        const double t = (joints[fl.coordinate] - fl.lo) * fl.cells_per_unit;
        if (!(t >= 0 && t < fl.cell_count) || !fl.hit[static_cast<std::size_t>(t)]) return false;
        // Callers may move the fixed base between queries: the table holds for the one it was built for.
        const Pose& p = m.chain.base_pose;
        return p.rot.m[0] == fl.base[0] && p.rot.m[1] == fl.base[1] && p.rot.m[3] == fl.base[2] &&
               p.rot.m[4] == fl.base[3] && p.pos.x == fl.base[4] && p.pos.y == fl.base[5];
    }

    // The items of `cells` with each cell's list ordered by the signed distance of its
    // obstacles from the cell's centre (lane_near_items).
    std::vector<std::uint16_t> nearest_first(const NearCells& cells) const {
        std::vector<std::uint16_t> items(cells.items(), cells.items() + cells.entries());
        const std::uint32_t* n = cells.counts();
        const std::uint32_t* start = cells.starts();
        std::vector<std::pair<double, std::uint16_t>> order;
        std::uint32_t c = 0;
        for (std::uint32_t z = 0; z < n[2]; ++z)
            for (std::uint32_t y = 0; y < n[1]; ++y)
                for (std::uint32_t x = 0; x < n[0]; ++x, ++c) {
                    const Vec3 p = cells.centre(x, y, z);
                    order.clear();
                    for (std::uint32_t j = start[c]; j < start[c + 1]; ++j)
                        order.emplace_back(np::signed_distance(obstacles[items[j]], p), items[j]);
                    std::sort(order.begin(), order.end());
                    for (std::size_t j = 0; j < order.size(); ++j) items[start[c] + j] = order[j].second;
                }
        return items;
    }

    void init_lanes(const Model& m) {
        bool ok = m.chain.links() < 64 && (linear || use_masks || !near_cells.empty());  // lanes::Model::obstacle_mode
        for (const LinkStep& st : steps) {
            lanes::Step o{};
            std::copy(st.next.rot.m, st.next.rot.m + 9, o.next_rot);
            o.next_pos[0] = st.next.pos.x, o.next_pos[1] = st.next.pos.y, o.next_pos[2] = st.next.pos.z;
            o.next_rotates = st.next_rotates;
            o.next_sparsity = st.next_sparsity;
            o.axis = st.axis;
            o.sign = st.sign;
            o.coordinate = st.coordinate;
            ok = ok && st.axis <= 2 && st.coordinate < 64;  // general axes: the scalar path
            lane_steps.push_back(o);
        }
        const Bodies& b = m.bodies;
        for (std::size_t i = 0; i < b.size(); ++i) {
            lanes::Body o{};
            o.frame = b.frame[i];
            o.kind = static_cast<std::uint8_t>(b.kind[i]);
            o.sparse_a = sparse_a[i], o.sparse_b = sparse_b[i];
            o.near_class = body_near_class.empty() ? 0 : body_near_class[i];
            std::copy(local[i].rot.m, local[i].rot.m + 9, o.local_rot);
            o.local_pos[0] = local[i].pos.x, o.local_pos[1] = local[i].pos.y, o.local_pos[2] = local[i].pos.z;
            o.half[0] = b.half[i].x, o.half[1] = b.half[i].y, o.half[2] = b.half[i].z;
            o.radius = b.radius[i];
            o.a[0] = local_a[i].x, o.a[1] = local_a[i].y, o.a[2] = local_a[i].z;
            o.b[0] = local_b[i].x, o.b[1] = local_b[i].y, o.b[2] = local_b[i].z;
            lane_bodies.push_back(o);
        }
        for (std::size_t k = 0; k < obstacles.size(); ++k) {
            const np::Shape& ob = obstacles[k];
            lanes::Obstacle o{};
            o.kind = static_cast<std::uint8_t>(ob.kind);
            o.aligned = aligned[k] != 0;
            std::copy(ob.pose.rot.m, ob.pose.rot.m + 9, o.rot);
            o.pos[0] = ob.pose.pos.x, o.pos[1] = ob.pose.pos.y, o.pos[2] = ob.pose.pos.z;
            o.half[0] = ob.half.x, o.half[1] = ob.half.y, o.half[2] = ob.half.z;
            o.outer = box_outer[k], o.inner = box_inner[k];
            o.radius = ob.radius;
            lane_obstacles.push_back(o);
        }
        lane_store.resize(lanes::scratch_doubles(b.size()) + 8);
        const auto aligned64 = [](std::vector<double>& v) {
            const auto at = reinterpret_cast<std::uintptr_t>(v.data());
            return reinterpret_cast<double*>((at + 63) & ~std::uintptr_t{63});
        };
        lane_scratch = aligned64(lane_store);
        // The obstacle boxes broadcast once, here: each field of each box kMaxLanes times.
        lanes::Model& lm = lane_model;
        // Groups of two neighbours in x (lanes::Model::group_begin), for the linear scan.
        std::vector<Aabb> boxes(obstacles.size()), group_box;
        for (std::size_t k = 0; k < boxes.size(); ++k) boxes[k] = {{olx[k], oly[k], olz[k]}, {ohx[k], ohy[k], ohz[k]}};
        // Two obstacles or fewer make one group whose union box only adds a test (narrow_passage.qs).
        if (linear && obstacles.size() > 2) {
            std::vector<std::uint8_t> order(obstacles.size());
            for (std::size_t k = 0; k < order.size(); ++k) order[k] = static_cast<std::uint8_t>(k);
            std::stable_sort(order.begin(), order.end(), [&](std::uint8_t a, std::uint8_t c) {
                return boxes[a].lo.x + boxes[a].hi.x < boxes[c].lo.x + boxes[c].hi.x;
            });
            for (std::size_t j = 0; j < order.size(); j += 2) {
                lm.group_begin[lm.group_count] = static_cast<std::uint8_t>(j);
                Aabb u = boxes[order[j]];
                if (j + 1 < order.size()) {
                    const Aabb& o = boxes[order[j + 1]];
                    u = {{std::min(u.lo.x, o.lo.x), std::min(u.lo.y, o.lo.y), std::min(u.lo.z, o.lo.z)},
                         {std::max(u.hi.x, o.hi.x), std::max(u.hi.y, o.hi.y), std::max(u.hi.z, o.hi.z)}};
                }
                group_box.push_back(u);
                ++lm.group_count;
            }
            lm.group_begin[lm.group_count] = static_cast<std::uint8_t>(order.size());
            std::copy(order.begin(), order.end(), lm.group_member);
        }
        const std::size_t box_count = linear ? obstacles.size() + group_box.size() : 0;
        lane_box_store.resize(box_count * lanes::kBoxFields * lanes::kMaxLanes + 8);
        double* boxes_out = aligned64(lane_box_store);
        for (std::size_t k = 0; k < box_count; ++k) {
            const Aabb& a = k < obstacles.size() ? boxes[k] : group_box[k - obstacles.size()];
            const double field[lanes::kBoxFields] = {a.lo.x, a.hi.x, a.lo.y, a.hi.y, a.lo.z, a.hi.z};
            for (std::size_t f = 0; f < lanes::kBoxFields; ++f)
                std::fill_n(boxes_out + (k * lanes::kBoxFields + f) * lanes::kMaxLanes, lanes::kMaxLanes, field[f]);
        }
        lm.steps = lane_steps.data();
        lm.bodies = lane_bodies.data();
        lm.obstacles = lane_obstacles.data();
        lm.obstacle_count = static_cast<std::uint32_t>(obstacles.size());
        lm.olx = olx.data(), lm.oly = oly.data(), lm.olz = olz.data();
        lm.ohx = ohx.data(), lm.ohy = ohy.data(), lm.ohz = ohz.data();
        lm.boxes = linear ? boxes_out : nullptr;
        lm.pair_a = tested_pairs->a.data(), lm.pair_b = tested_pairs->b.data();
        lm.world_planar = planar;
        lm.ball = ball;
        lm.obstacle_mode = linear ? lanes::ObstacleMode::Scan : use_masks ? lanes::ObstacleMode::Masks : lanes::ObstacleMode::Cells;
        if (use_masks) {
            ok = ok && masks.words() == 1;
            lm.masks.axes = masks.axes();
            for (int a = 0; a < 3; ++a) lm.masks.lo[a] = masks.lo()[a], lm.masks.inv[a] = masks.inv()[a];
            lm.masks.starts = masks.starts(), lm.masks.ends = masks.ends(), lm.masks.all = masks.all();
        }
        if (!near_cells.empty()) {
            lanes::Near& n = lm.near;
            const NearCells& grid0 = near_cells[0];
            for (int a = 0; a < 3; ++a)
                n.lo[a] = grid0.lo()[a], n.inv[a] = grid0.inv()[a], n.limit[a] = grid0.limits()[a], n.n[a] = grid0.counts()[a];
            n.outside = static_cast<std::uint32_t>(grid0.cells());
            lane_near_items.reserve(near_cells.size());  // pointers into each are kept
            for (std::size_t c = 0; c < near_cells.size(); ++c) {
                lanes::Near::Lists& li = n.lists[c];
                for (int a = 0; a < 3; ++a) li.far_lo[a] = near_cells[c].far_lo()[a], li.far_hi[a] = near_cells[c].far_hi()[a];
                li.start = near_cells[c].starts();
                li.items = lane_near_items.emplace_back(nearest_first(near_cells[c])).data();
            }
            lane_box4_store.assign(obstacles.size() * 8 + 8, 0.0);
            double* box4 = aligned64(lane_box4_store);
            for (std::size_t k = 0; k < obstacles.size(); ++k) {
                const double field[8] = {olx[k], oly[k], olz[k], 0, ohx[k], ohy[k], ohz[k], 0};
                std::copy(field, field + 8, box4 + 8 * k);
            }
            n.box4 = box4;
        }
        lm.context = this;
        lm.obstacle_exact = &lane_obstacle_exact;
        lm.pair_exact = &lane_pair_exact;
        lm.segment_box_rest = &lane_segment_box_rest;
        lane_pending_index.resize(lanes::kSieveChunk);
        lane_pair_scratch.reserve(m.levels.size());  // Query::pair_scratch points into each
        const SelfPairs& p = *tested_pairs;
        for (std::size_t li = 0; li < m.levels.size(); ++li) {
            const Level& l = m.levels[li];
            const std::uint32_t pair_begin = pairs_begin[li], pair_end = pairs_end[li];
            bool level_ok = ok && l.body_begin <= l.body_end;
            for (std::uint32_t k = pair_begin; k < pair_end; ++k)
                level_ok = level_ok && p.a[k] >= l.body_begin && p.a[k] < l.body_end && p.b[k] >= l.body_begin &&
                           p.b[k] < l.body_end;
            for (std::uint32_t i = l.body_begin; i < l.body_end; ++i) level_ok = level_ok && b.frame[i] <= l.links;
            lane_level_ok.push_back(level_ok);
            lanes::Query lq{};
            lq.base = static_cast<std::uint8_t>(l.base);
            lq.body_begin = l.body_begin, lq.body_end = l.body_end;
            lq.pair_begin = pair_begin, lq.pair_end = pair_end;
            std::vector<std::uint32_t> at;
            for (std::uint32_t k = pair_begin; k < pair_end && level_ok; ++k)
                for (const std::uint32_t i : {p.a[k], p.b[k]})
                    at.push_back(static_cast<std::uint32_t>((i - l.body_begin) * lanes::kPerBody));
            lane_pair_scratch.push_back(std::move(at));
            lq.pair_scratch = lane_pair_scratch.back().data();
            lq.joint_offset = static_cast<std::uint32_t>(joint_offset(l.base));
            lq.reach = reach[lane_query.size()].data();
            lq.fixed_clear = lanes::FixedClear::NotFixed;
            lq.stride = l.stride;
            lq.scratch = lane_scratch;
            lq.pending_index = lane_pending_index.data();
            lane_query.push_back(lq);
            first_hit_rate.push_back(0);
        }
        set_isa(default_simd());
        set_every_isa(default_simd_every());
    }

    // The lane path's entry points built for `want` (null for Scalar); false where there are none.
    using FirstEntry = std::int64_t (*)(const lanes::Model&, const lanes::Query&);
    using AllEntry = std::size_t (*)(const lanes::Model&, const lanes::Query&, std::uint8_t*);
    static bool lane_entries(SimdIsa want, FirstEntry& first, AllEntry& all) {
        if (!simd_supported(want)) return false;
        switch (want) {
            case SimdIsa::Scalar: first = nullptr, all = nullptr; return true;
            case SimdIsa::Sse2: first = &lanes::first_sse2, all = &lanes::all_sse2; return true;
#ifdef QS_WIDE_LANES
            case SimdIsa::Avx2: first = &lanes::first_avx2, all = &lanes::all_avx2; return true;
            case SimdIsa::Avx512: first = &lanes::first_avx512, all = &lanes::all_avx512; return true;
#endif
            default: return false;
        }
    }
    bool set_isa(SimdIsa want) {
        AllEntry unused = nullptr;
        if (!lane_entries(want, lane_first, unused)) return false;
        isa = want;
        return true;
    }
    bool set_every_isa(SimdIsa want) {
        FirstEntry unused = nullptr;
        if (!lane_entries(want, unused, lane_all)) return false;
        every_isa = want;
        return true;
    }

    static np::Shape to_shape(const lanes::Shape& s) {
        np::Shape o;
        o.kind = static_cast<ShapeKind>(s.kind);
        std::copy(s.rot, s.rot + 9, o.pose.rot.m);
        o.pose.pos = {s.pos[0], s.pos[1], s.pos[2]};
        o.half = {s.half[0], s.half[1], s.half[2]};
        o.radius = s.radius;
        o.a = {s.a[0], s.a[1], s.a[2]};
        o.b = {s.b[0], s.b[1], s.b[2]};
        return o;
    }
    // The lane path's way back to the scalar exact tests: the same functions collide_impl calls.
    static bool lane_obstacle_exact(void* context, const lanes::Shape& s, std::uint32_t k) noexcept {
        return static_cast<const Impl*>(context)->overlap(to_shape(s), k);
    }
    static bool lane_pair_exact(void*, const lanes::Shape& a, const lanes::Shape& b) noexcept {
        return np::overlap(to_shape(a), to_shape(b));
    }
    static bool lane_segment_box_rest(const double* la, const double* lb, const double* h, double limit) noexcept {
        return np::local_segment_box_within({la[0], la[1], la[2]}, {lb[0], lb[1], lb[2]}, {h[0], h[1], h[2]}, limit);
    }

    // Whether a fixed base's frame-0 ball clears every obstacle (cached per base position).
    template <bool kPlanar>
    bool fixed_base_ball_clear(const Model& m, std::size_t level_index) {
        const Vec3 at = m.chain.base_pose.pos;
        if (at.x != fixed_base_at.x || at.y != fixed_base_at.y || at.z != fixed_base_at.z) {
            fixed_base_at = at;
            std::fill(fixed_base_clear.begin(), fixed_base_clear.end(), std::int8_t{-1});
        }
        std::int8_t& known = fixed_base_clear[level_index];
        if (known < 0) known = ball_clear<kPlanar>(at, reach[level_index][0]) ? 1 : 0;
        return known == 1;
    }

    // The batch's lane query (the level's, with the fixed base's pose and the batch).
    lanes::Query lane_batch(const Model& m, std::size_t level_index, const double* q, std::size_t count,
                            std::size_t stride, bool planar_batch) {
        lanes::Query lq = lane_query[level_index];
        lq.planar = planar_batch;
        if (lq.base == static_cast<std::uint8_t>(BaseMode::None)) {  // only a fixed base reads its pose
            if (ball && !obstacles.empty())
                lq.fixed_clear = (planar_batch ? fixed_base_ball_clear<true>(m, level_index)
                                               : fixed_base_ball_clear<false>(m, level_index))
                                  ? lanes::FixedClear::Yes
                                  : lanes::FixedClear::No;
            const Pose& t = m.chain.base_pose;
            std::copy(t.rot.m, t.rot.m + 9, lane_model.base_rot);
            lane_model.base_pos[0] = t.pos.x, lane_model.base_pos[1] = t.pos.y, lane_model.base_pos[2] = t.pos.z;
        }
        lq.configs = q;
        lq.count = count;
        lq.stride = stride;
        return lq;
    }

    // The frame-0 reach test of a moving base, per level, is skipped while it rarely succeeds
    // (a robot whose reach spans the obstacles): one try in 16 keeps the figures current.
    struct BallStats {
        std::uint32_t tries = 0, wins = 0, skipped = 0;
        bool worth_trying() {
            if (tries < 32 || wins * 8 >= tries || ++skipped % 16 == 0) return true;
            return false;
        }
        void record(bool win) {
            ++tries;
            wins += win;
            if (tries == 1024) tries /= 2, wins /= 2;
        }
    };
    std::vector<BallStats> ball_stats;

    // Whether the ball (c, r) misses every obstacle box, with a margin for rounding in c.
    // kPlanar: c.z = 0 and every box spans z = 0, so the z gap is zero.
    template <bool kPlanar>
    [[nodiscard]] bool ball_clear(Vec3 c, double r) const {
        if (r < 0) return true;
        const double rr = r + 1e-9 * (std::fabs(c.x) + std::fabs(c.y) + std::fabs(c.z));
        const double r2 = rr * rr;
        const std::size_t n = olx.size();
        bool hit = false;
        for (std::size_t k = 0; k < n; ++k) {
            const double dx = std::max(std::max(olx[k] - c.x, c.x - ohx[k]), 0.0);
            const double dy = std::max(std::max(oly[k] - c.y, c.y - ohy[k]), 0.0);
            if constexpr (kPlanar) {
                hit |= dx * dx + dy * dy <= r2;
            } else {
                const double dz = std::max(std::max(olz[k] - c.z, c.z - ohz[k]), 0.0);
                hit |= dx * dx + dy * dy + dz * dz <= r2;
            }
        }
        return !hit;
    }

    // Places body i from its link frame. Capsule end points and sphere centres are mapped from
    // link-frame points precomputed once; only boxes need the full rotation product.
    [[gnu::always_inline]] void place_body(std::uint32_t i, const Pose& frame) {
        np::Shape& s = body[i];
        if (s.kind == ShapeKind::Box) {
            s.pose = frame * local[i];
        } else {
            s.a = rotate_sparse(frame.rot, local_a[i], sparse_a[i]) + frame.pos;
            s.b = s.kind == ShapeKind::Capsule ? rotate_sparse(frame.rot, local_b[i], sparse_b[i]) + frame.pos : s.a;
        }
        body_box[i] = bounds(s);
    }

    // Body shape s against obstacle k. In a planar scene a capsule or disk against a box (all at
    // z = 0, boxes turned about z) takes the 2D test, which computes the same numbers as the 3D
    // one without the terms that are exactly zero there.
    [[gnu::always_inline]] bool overlap(const np::Shape& s, std::size_t k) const {
        const np::Shape& o = obstacles[k];
        if (planar && s.kind != ShapeKind::Box && o.kind == ShapeKind::Box && s.a.z == 0 && s.b.z == 0)
            return aligned[k] ? np::segment_box_within_planar<true>(s.a, s.b, o.pose, o.half, s.radius)
                              : np::segment_box_within_planar(s.a, s.b, o.pose, o.half, s.radius);
        if (o.kind == ShapeKind::Box && s.kind != ShapeKind::Box)
            return np::segment_box_within_radii(s.a, s.b, o.pose, o.half, s.radius, box_outer[k], box_inner[k]);
        return np::overlap(s, o);
    }

    // Planar counterparts of next_frame and place_body (see collide_impl).
    [[gnu::always_inline]] static void next_frame2(const LinkStep& st, const Frame2& p, const double* joints, Frame2& o) {
        place2(p, st.next.pos, st.next_sparsity, o.x, o.y);
        if (st.next_rotates) {
            const double* b = st.next.rot.m;
            o.m0 = p.m0 * b[0] + p.m1 * b[3];
            o.m1 = p.m0 * b[1] + p.m1 * b[4];
            o.m3 = p.m3 * b[0] + p.m4 * b[3];
            o.m4 = p.m3 * b[1] + p.m4 * b[4];
        } else {
            o.m0 = p.m0, o.m1 = p.m1, o.m3 = p.m3, o.m4 = p.m4;
        }
        if (st.axis < 0) return;
        double sn = 0, cs = 1;
        sin_cos(st.sign * joints[st.coordinate], sn, cs);
        const double a0 = o.m0, b0 = o.m1, a1 = o.m3, b1 = o.m4;
        o.m0 = cs * a0 + sn * b0;
        o.m1 = cs * b0 - sn * a0;
        o.m3 = cs * a1 + sn * b1;
        o.m4 = cs * b1 - sn * a1;
    }

    // f * v (x, y) for v of the given sparsity (kinematics.hpp): the full expression's values.
    [[gnu::always_inline]] static void place2(const Frame2& f, Vec3 v, std::int8_t kind, double& x, double& y) {
        switch (kind) {
            case 0: x = f.m0 * v.x + f.x, y = f.m3 * v.x + f.y; break;
            case 1: x = f.m1 * v.y + f.x, y = f.m4 * v.y + f.y; break;
            case 2:
            case 3: x = f.x, y = f.y; break;  // z does not enter the 2x2 block
            default: x = (f.m0 * v.x + f.m1 * v.y) + f.x, y = (f.m3 * v.x + f.m4 * v.y) + f.y; break;
        }
    }

    [[gnu::always_inline]] void place_body2(std::uint32_t i, const Frame2& f) {
        np::Shape& s = body[i];
        s.a.z = s.b.z = 0;
        place2(f, local_a[i], sparse_a[i], s.a.x, s.a.y);
        if (s.kind == ShapeKind::Capsule) place2(f, local_b[i], sparse_b[i], s.b.x, s.b.y);
        else s.b = s.a;
        body_box[i] = bounds(s);
    }

    // overlap() for a body placed by place_body2 (a disk or capsule at z = 0) in a planar scene.
    [[gnu::always_inline]] bool overlap2(const np::Shape& s, std::size_t k) const {
        const np::Shape& o = obstacles[k];
        if (o.kind != ShapeKind::Box) return np::overlap(s, o);
        return aligned[k] ? np::segment_box_within_planar<true>(s.a, s.b, o.pose, o.half, s.radius)
                          : np::segment_box_within_planar(s.a, s.b, o.pose, o.half, s.radius);
    }

    // The obstacle hit by body i (placed), or kNone. kPlanar (placed by place_body2): every
    // box, the body's and the obstacles', spans z = 0 (checked at construction), so the z
    // overlap is certain and is not tested.
    template <bool kPlanar>
    [[gnu::always_inline]] std::uint32_t hit_obstacle(std::uint32_t i) {
        const np::Shape& s = body[i];
        const Aabb& q = body_box[i];
        if (linear) {
            const std::size_t n = olx.size();
            for (std::size_t k = 0; k < n; ++k) {
                if (!(olx[k] <= q.hi.x && q.lo.x <= ohx[k] && oly[k] <= q.hi.y && q.lo.y <= ohy[k])) continue;
                if constexpr (kPlanar) {
                    if (overlap2(s, k)) return static_cast<std::uint32_t>(k);
                } else if (olz[k] <= q.hi.z && q.lo.z <= ohz[k] && overlap(s, k)) {
                    return static_cast<std::uint32_t>(k);
                }
            }
            return kNone;
        }
        std::uint32_t which = kNone;
        if (use_masks) {
            // The masks' candidates in increasing order, each box tested as the scan over all
            // of them did: the same first obstacle.
            (void)masks.any(q, [&](std::uint32_t k) {
                if (!(olx[k] <= q.hi.x && q.lo.x <= ohx[k] && oly[k] <= q.hi.y && q.lo.y <= ohy[k] &&
                      olz[k] <= q.hi.z && q.lo.z <= ohz[k] && overlap(s, k)))
                    return false;
                which = k;
                return true;
            });
            return which;
        }
        if (!near_cells.empty()) {
            // Only obstacles listed in the centre's cell can come within the body's ball, and
            // the rest fail the exact test anyway: the same verdict as the grid's candidates,
            // and since each class lists them in increasing order, the same first obstacle.
            const NearCells& nc = near_cells[body_near_class[i]];
            const std::uint32_t c = nc.cell_of(centre(s));
            for (const std::uint16_t* k = nc.begin(c), *e = nc.end(c); k != e; ++k)
                if (olx[*k] <= q.hi.x && q.lo.x <= ohx[*k] && oly[*k] <= q.hi.y && q.lo.y <= ohy[*k] &&
                    olz[*k] <= q.hi.z && q.lo.z <= ohz[*k] && overlap(s, *k))
                    return *k;
            return kNone;
        }
        (void)grid.any(q, grid_scratch, [&](std::uint32_t k) {
            if (!overlap(s, k)) return false;
            which = k;
            return true;
        });
        return which;
    }

    // Whether the level takes the planar path (the fixed base pose is read per call: callers
    // may move it between queries).
    bool planar_path(const Model& m, std::size_t level_index) const {
        const Planar p = level_planar[level_index];
        return p == Planar::Always || (p == Planar::IfFlatBase && flat(m.chain.base_pose));
    }

    // Forward kinematics fused with the obstacle test: each link frame is computed when its
    // first body is reached, so a hit on an early link skips the rest of the chain. With few
    // obstacles, a ball around each new frame bounding every later body ends the obstacle tests
    // once it clears them all (and the query, when the level has no self pairs). Self pairs
    // follow once every body is placed. Returns whether configuration q collides.
    template <bool kWantContact>
    bool collide(const Model& m, std::size_t level_index, const double* q, Contact* contact) {
        if (planar_path(m, level_index)) return collide_impl<kWantContact, true>(m, level_index, q, contact);
        return collide_impl<kWantContact, false>(m, level_index, q, contact);
    }

    // The first colliding configuration of a batch, or -1; the path is chosen once per batch.
    template <bool kPlanar>
    std::int64_t first(const Model& m, std::size_t level_index, const double* q, std::size_t count, std::size_t stride) {
        for (std::size_t c = 0; c < count; ++c)
            if (collide_impl<false, kPlanar>(m, level_index, q + c * stride, nullptr)) return static_cast<std::int64_t>(c);
        return -1;
    }

    // A pose that keeps the plane z = 0 in place (a rotation about z, no z offset).
    static bool flat(const Pose& p) {
        const double* r = p.rot.m;
        // Exact comparisons with 0 in one branch: either zero's sign bit shifted out.
        std::uint64_t z[5];
        std::memcpy(&z[0], &p.pos.z, 8), std::memcpy(&z[1], &r[2], 8), std::memcpy(&z[2], &r[5], 8);
        std::memcpy(&z[3], &r[6], 8), std::memcpy(&z[4], &r[7], 8);
        return ((z[0] | z[1] | z[2] | z[3] | z[4]) << 1) == 0 && r[8] == 1;
    }

    // kPlanar: the chain stays in the plane (checked at construction), so frames keep the upper
    // 2x2 block of the rotation and x, y: the same operations as the 3D path on the entries that
    // are not exact zeros there, hence the same numbers and verdicts.
    template <bool kWantContact, bool kPlanar>
    bool collide_impl(const Model& m, std::size_t level_index, const double* q, Contact* contact) {
        const Level& level = m.levels[level_index];
        const Chain& chain = m.chain;
        const double* joints = q + level_joint_offset[level_index];
        if constexpr (kPlanar && !kWantContact) {
            if (first_link_hit(m, level_index, joints)) return true;
        }
        const double* r = reach[level_index].data();
        const std::uint32_t begin = level.body_begin, end = level.body_end;
        const std::uint32_t pair_begin = pairs_begin[level_index], pair_end = pairs_end[level_index];
        const bool has_pairs = pair_begin < pair_end;
        bool clear = obstacles.empty();
        if (ball && !clear) {
            const Vec3 at = base_position(chain, level.base, q);
            if (level.base == BaseMode::None) {
                clear = fixed_base_ball_clear<kPlanar>(m, level_index);
            } else if (BallStats& st = ball_stats[level_index]; st.worth_trying()) {
                clear = ball_clear<kPlanar>(at, r[0]);
                st.record(clear);
            }
            if (clear && !has_pairs) return false;
        }
        if constexpr (kPlanar) {
            Frame2& b = frames2[0];
            switch (level.base) {
                case BaseMode::R2: b = {1, 0, 0, 1, q[0], q[1]}; break;
                case BaseMode::SE2: {
                    double sn = 0, cs = 1;
                    sin_cos(q[2], sn, cs);
                    b = {cs, -sn, sn, cs, q[0], q[1]};
                    break;
                }
                default: {
                    const Pose& t = chain.base_pose;
                    b = {t.rot.m[0], t.rot.m[1], t.rot.m[3], t.rot.m[4], t.pos.x, t.pos.y};
                    break;
                }
            }
        } else {
            frames[0] = base_frame(chain, level, q);
        }
        std::size_t placed = 0;  // frames 0..placed are valid
        // With self pairs the rest of the chain is needed anyway, and a ball test per frame
        // costs about what it saves; without them a clear ball ends the query.
        const bool ball_per_frame = ball && !has_pairs;
        for (std::uint32_t i = begin; i < end; ++i) {
            const std::size_t f = m.bodies.frame[i];
            for (; placed < f; ++placed) {
                if constexpr (kPlanar) {
                    next_frame2(steps[placed], frames2[placed], joints, frames2[placed + 1]);
                    if (ball_per_frame && ball_clear<true>({frames2[placed + 1].x, frames2[placed + 1].y, 0}, r[placed + 1]))
                        return false;
                } else {
                    next_frame(steps[placed], frames[placed], joints, frames[placed + 1]);
                    if (ball_per_frame && ball_clear<false>(frames[placed + 1].pos, r[placed + 1])) return false;
                }
            }
            if constexpr (kPlanar) place_body2(i, frames2[f]);
            else place_body(i, frames[f]);
            if (clear) continue;
            const std::uint32_t which = hit_obstacle<kPlanar>(i);
            if (which != kNone) {
                if constexpr (kWantContact) *contact = {false, i, which};
                return true;
            }
        }
        const SelfPairs& p = *tested_pairs;
        if constexpr (!kWantContact) {
            if (last_pair >= pair_begin && last_pair < pair_end) {
                const std::uint32_t a = p.a[last_pair], b = p.b[last_pair];
                if (overlaps(body_box[a], body_box[b]) && np::overlap(body[a], body[b])) return true;
            }
        }
        for (std::uint32_t k = pair_begin; k < pair_end; ++k) {
            const std::uint32_t a = p.a[k], b = p.b[k];
            if (overlaps(body_box[a], body_box[b]) && np::overlap(body[a], body[b])) {
                if constexpr (kWantContact) *contact = {true, a, b};
                else last_pair = k;
                return true;
            }
        }
        return false;
    }
};

NativeChecker::NativeChecker(const Model& model) : model_(&model), impl_(std::make_unique<Impl>(model)) {}
NativeChecker::~NativeChecker() = default;
NativeChecker::NativeChecker(NativeChecker&&) noexcept = default;
NativeChecker& NativeChecker::operator=(NativeChecker&&) noexcept = default;

std::int64_t NativeChecker::first_collision(std::size_t level, std::span<const double> configs) {
    Impl& im = *impl_;
    const std::size_t stride = model_->levels[level].stride;
    const bool planar = im.planar_path(*model_, level);
    const auto scalar = [&](std::size_t from, std::size_t n) {
        return planar ? im.first<true>(*model_, level, configs.data() + from * stride, n, stride)
                      : im.first<false>(*model_, level, configs.data() + from * stride, n, stride);
    };
    // A level without coordinates has exactly one configuration. Two or more: no division yet,
    // since a level whose batches usually end at their first configuration needs no count.
    const bool several = stride && configs.size() >= 2 * stride;
    if (several && im.lane_first && im.lane_level_ok[level]) {
        std::int32_t& rate = im.first_hit_rate[level];
        const std::size_t from = rate > 2048 ? 1 : 0;
        if (from && scalar(0, 1) == 0) {
            rate += (4096 - rate) / 16;
            ++checks_;
            return 0;
        }
        const std::size_t count = configs.size() / stride;
        const std::int64_t h =
            count - from >= 2
                ? im.lane_first(im.lane_model, im.lane_batch(*model_, level, configs.data() + from * stride, count - from, stride, planar))
                : scalar(from, count - from);
        const std::int64_t hit = h < 0 ? -1 : h + static_cast<std::int64_t>(from);
        rate += ((hit == 0 ? 4096 : 0) - rate) / 16;
        checks_ += hit < 0 ? count : static_cast<std::size_t>(hit) + 1;
        return hit;
    }
    const std::size_t count = stride ? configs.size() / stride : 1;
    const std::int64_t hit = scalar(0, count);
    checks_ += hit < 0 ? count : static_cast<std::size_t>(hit) + 1;
    return hit;
}

std::size_t NativeChecker::collisions(std::size_t level, std::span<const double> configs,
                                     std::span<std::uint8_t> in_collision) {
    Impl& im = *impl_;
    const std::size_t stride = model_->levels[level].stride;
    const std::size_t count = stride ? configs.size() / stride : 1;
    assert(in_collision.size() >= count);
    checks_ += count;
    const bool planar = im.planar_path(*model_, level);
    if (count >= 2 && im.lane_all && im.lane_level_ok[level])
        return im.lane_all(im.lane_model, im.lane_batch(*model_, level, configs.data(), count, stride, planar),
                           in_collision.data());
    std::size_t hits = 0;
    for (std::size_t c = 0; c < count; ++c) {
        const double* q = configs.data() + c * stride;
        const bool hit = planar ? im.first<true>(*model_, level, q, 1, stride) == 0
                                : im.first<false>(*model_, level, q, 1, stride) == 0;
        in_collision[c] = hit ? 1 : 0;
        hits += hit ? 1 : 0;
    }
    return hits;
}

bool NativeChecker::set_simd(SimdIsa isa) { return impl_->set_isa(isa) && impl_->set_every_isa(isa); }
SimdIsa NativeChecker::simd() const { return impl_->isa; }
SimdIsa NativeChecker::simd_every() const { return impl_->every_isa; }

std::optional<Contact> NativeChecker::find_contact(std::size_t level, const double* q) {
    ++checks_;
    Contact c;
    if (impl_->collide<true>(*model_, level, q, &c)) return c;
    return std::nullopt;
}

std::string describe(const Model& model, const Contact& contact) {
    const auto& names = model.bodies.name;
    std::string s = "body " + names[contact.body] + " hits ";
    if (contact.self) return s + "body " + names[contact.other] + " (self-collision)";
    const Obstacles& o = model.obstacles;
    std::size_t k = contact.other;
    if (k < o.box_name.size()) return s + "box " + o.box_name[k];
    k -= o.box_name.size();
    // The file's own word: a round obstacle of a plane world is a `disk`.
    if (k < o.sphere_name.size()) return s + (model.world == WorldKind::Plane ? "disk " : "sphere ") + o.sphere_name[k];
    k -= o.sphere_name.size();
    if (k < o.capsule_name.size()) return s + "capsule " + o.capsule_name[k];
    return s + "obstacle #" + std::to_string(contact.other);
}

}  // namespace qs
