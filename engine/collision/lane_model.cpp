#include "engine/collision/lane_model.hpp"

#include <algorithm>
#include <utility>

namespace qs {

// The lane units read shape kinds and base modes as plain bytes, and mirror the scene's limits
// (collision_lanes.hpp).
static_assert(lanes::kBox == static_cast<std::uint8_t>(ShapeKind::Box) &&
              lanes::kSphere == static_cast<std::uint8_t>(ShapeKind::Sphere) &&
              lanes::kCapsule == static_cast<std::uint8_t>(ShapeKind::Capsule));
static_assert(lanes::kNone == static_cast<std::uint8_t>(BaseMode::None) &&
              lanes::kR2 == static_cast<std::uint8_t>(BaseMode::R2) &&
              lanes::kSE2 == static_cast<std::uint8_t>(BaseMode::SE2) &&
              lanes::kR3 == static_cast<std::uint8_t>(BaseMode::R3) &&
              lanes::kSE3 == static_cast<std::uint8_t>(BaseMode::SE3));
static_assert(lanes::kLinearObstacles == kLinearObstacles && lanes::kNearClasses == kNearClasses);
static_assert(lanes::kMaskBins == AxisMasks::kBins);
static_assert(kLinearObstacles <= 255, "lanes::Model::group_member holds obstacle numbers in bytes");

namespace {

double* aligned64(std::vector<double>& v) {
    const auto at = reinterpret_cast<std::uintptr_t>(v.data());
    return reinterpret_cast<double*>((at + 63) & ~std::uintptr_t{63});
}

np::Shape to_shape(const lanes::Shape& s) {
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
// The lane path's way back to the scalar exact tests: the same functions the scalar query calls.
bool lane_obstacle_exact(void* context, const lanes::Shape& s, std::uint32_t k) noexcept {
    return obstacle_overlap(*static_cast<const CollisionScene*>(context), to_shape(s), k);
}
bool lane_pair_exact(void*, const lanes::Shape& a, const lanes::Shape& b) noexcept {
    return np::overlap(to_shape(a), to_shape(b));
}
bool lane_segment_box_rest(const double* la, const double* lb, const double* h, double limit) noexcept {
    return np::local_segment_box_within({la[0], la[1], la[2]}, {lb[0], lb[1], lb[2]}, {h[0], h[1], h[2]}, limit);
}

// The items of `cells` with each cell's list ordered by the signed distance of its obstacles
// from the cell's centre (LaneModel::near_items_).
std::vector<std::uint16_t> nearest_first(const CollisionScene& sc, const NearCells& cells) {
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
                    order.emplace_back(np::signed_distance(sc.obstacles[items[j]], p), items[j]);
                std::sort(order.begin(), order.end());
                for (std::size_t j = 0; j < order.size(); ++j) items[start[c] + j] = order[j].second;
            }
    return items;
}

lanes::Step plain(const LinkStep& st) {
    lanes::Step o{};
    std::copy(st.next.rot.m, st.next.rot.m + 9, o.next_rot);
    o.next_pos[0] = st.next.pos.x, o.next_pos[1] = st.next.pos.y, o.next_pos[2] = st.next.pos.z;
    o.next_rotates = st.next_rotates;
    o.next_sparsity = st.next_sparsity;
    o.axis = st.axis;
    o.sign = st.sign;
    o.coordinate = st.coordinate;
    return o;
}

lanes::Body plain_body(const CollisionScene& sc, const Bodies& b, std::size_t i) {
    lanes::Body o{};
    o.frame = b.frame[i];
    o.kind = static_cast<std::uint8_t>(b.kind[i]);
    o.sparse_a = sc.sparse_a[i], o.sparse_b = sc.sparse_b[i];
    o.near_class = sc.body_near_class.empty() ? 0 : sc.body_near_class[i];
    const Pose& local = sc.local[i];
    std::copy(local.rot.m, local.rot.m + 9, o.local_rot);
    o.local_pos[0] = local.pos.x, o.local_pos[1] = local.pos.y, o.local_pos[2] = local.pos.z;
    o.half[0] = b.half[i].x, o.half[1] = b.half[i].y, o.half[2] = b.half[i].z;
    o.radius = b.radius[i];
    o.a[0] = sc.local_a[i].x, o.a[1] = sc.local_a[i].y, o.a[2] = sc.local_a[i].z;
    o.b[0] = sc.local_b[i].x, o.b[1] = sc.local_b[i].y, o.b[2] = sc.local_b[i].z;
    return o;
}

lanes::Obstacle plain_obstacle(const CollisionScene& sc, std::size_t k) {
    const np::Shape& ob = sc.obstacles[k];
    lanes::Obstacle o{};
    o.kind = static_cast<std::uint8_t>(ob.kind);
    o.aligned = sc.aligned[k] != 0;
    std::copy(ob.pose.rot.m, ob.pose.rot.m + 9, o.rot);
    o.pos[0] = ob.pose.pos.x, o.pos[1] = ob.pose.pos.y, o.pos[2] = ob.pose.pos.z;
    o.half[0] = ob.half.x, o.half[1] = ob.half.y, o.half[2] = ob.half.z;
    o.outer = sc.box_outer[k], o.inner = sc.box_inner[k];
    o.radius = ob.radius;
    return o;
}

}  // namespace

LaneModel::LaneModel(const CollisionScene& sc, const Model& m) {
    bool ok = m.chain.links() < 64 && sc.broad != BroadPhase::Grid;  // lanes::Model::obstacle_mode
    for (const LinkStep& st : sc.steps) {
        ok = ok && st.axis <= 2 && st.coordinate < 64;  // general axes: the scalar path
        steps_.push_back(plain(st));
    }
    for (std::size_t i = 0; i < m.bodies.size(); ++i) bodies_.push_back(plain_body(sc, m.bodies, i));
    for (std::size_t k = 0; k < sc.obstacles.size(); ++k) obstacles_.push_back(plain_obstacle(sc, k));
    scratch_store_.resize(lanes::scratch_doubles(m.bodies.size()) + 8);
    lanes::Model& lm = model;
    init_linear_boxes(sc);
    lm.steps = steps_.data();
    lm.bodies = bodies_.data();
    lm.obstacles = obstacles_.data();
    lm.obstacle_count = static_cast<std::uint32_t>(sc.obstacles.size());
    lm.olx = sc.olx.data(), lm.oly = sc.oly.data(), lm.olz = sc.olz.data();
    lm.ohx = sc.ohx.data(), lm.ohy = sc.ohy.data(), lm.ohz = sc.ohz.data();
    lm.pair_a = sc.tested_pairs->a.data(), lm.pair_b = sc.tested_pairs->b.data();
    lm.world_planar = sc.planar;
    lm.ball = sc.ball;
    lm.obstacle_mode = sc.broad == BroadPhase::Scan    ? lanes::ObstacleMode::Scan
                       : sc.broad == BroadPhase::Masks ? lanes::ObstacleMode::Masks
                                                       : lanes::ObstacleMode::Cells;
    if (sc.broad == BroadPhase::Masks) {
        const AxisMasks& masks = sc.masks;
        ok = ok && masks.words() == 1;
        lm.masks.axes = masks.axes();
        for (int a = 0; a < 3; ++a) lm.masks.lo[a] = masks.lo()[a], lm.masks.inv[a] = masks.inv()[a];
        lm.masks.starts = masks.starts(), lm.masks.ends = masks.ends(), lm.masks.all = masks.all();
    }
    if (sc.broad == BroadPhase::Cells) init_near(sc);
    lm.context = const_cast<CollisionScene*>(&sc);  // read only (lane_obstacle_exact)
    lm.obstacle_exact = &lane_obstacle_exact;
    lm.pair_exact = &lane_pair_exact;
    lm.segment_box_rest = &lane_segment_box_rest;
    init_queries(sc, m, ok);
}

// With BroadPhase::Scan: the obstacle boxes broadcast once, here (each field of each box
// kMaxLanes times), and groups of two neighbours in x (lanes::Model::group_begin).
void LaneModel::init_linear_boxes(const CollisionScene& sc) {
    lanes::Model& lm = model;
    const bool linear = sc.broad == BroadPhase::Scan;
    const std::size_t n = sc.obstacles.size();
    std::vector<Aabb> boxes(n), group_box;
    for (std::size_t k = 0; k < n; ++k) boxes[k] = {{sc.olx[k], sc.oly[k], sc.olz[k]}, {sc.ohx[k], sc.ohy[k], sc.ohz[k]}};
    // Two obstacles or fewer make one group whose union box only adds a test (narrow_passage.qs).
    if (linear && n > 2) {
        std::vector<std::uint8_t> order(n);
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
    const std::size_t box_count = linear ? n + group_box.size() : 0;
    box_store_.resize(box_count * lanes::kBoxFields * lanes::kMaxLanes + 8);
    double* boxes_out = aligned64(box_store_);
    for (std::size_t k = 0; k < box_count; ++k) {
        const Aabb& a = k < n ? boxes[k] : group_box[k - n];
        const double field[lanes::kBoxFields] = {a.lo.x, a.hi.x, a.lo.y, a.hi.y, a.lo.z, a.hi.z};
        for (std::size_t f = 0; f < lanes::kBoxFields; ++f)
            std::fill_n(boxes_out + (k * lanes::kBoxFields + f) * lanes::kMaxLanes, lanes::kMaxLanes, field[f]);
    }
    lm.boxes = linear ? boxes_out : nullptr;
}

// BroadPhase::Cells in plain form (lanes::Near).
void LaneModel::init_near(const CollisionScene& sc) {
    lanes::Near& n = model.near;
    const NearCells& grid0 = sc.near_cells[0];
    for (int a = 0; a < 3; ++a)
        n.lo[a] = grid0.lo()[a], n.inv[a] = grid0.inv()[a], n.limit[a] = grid0.limits()[a], n.n[a] = grid0.counts()[a];
    n.outside = static_cast<std::uint32_t>(grid0.cells());
    near_items_.reserve(sc.near_cells.size());  // pointers into each are kept
    for (std::size_t c = 0; c < sc.near_cells.size(); ++c) {
        const NearCells& cells = sc.near_cells[c];
        lanes::Near::Lists& li = n.lists[c];
        for (int a = 0; a < 3; ++a) li.far_lo[a] = cells.far_lo()[a], li.far_hi[a] = cells.far_hi()[a];
        li.start = cells.starts();
        li.items = near_items_.emplace_back(nearest_first(sc, cells)).data();
    }
    const std::size_t count = sc.obstacles.size();
    box4_store_.assign(count * 8 + 8, 0.0);
    double* box4 = aligned64(box4_store_);
    for (std::size_t k = 0; k < count; ++k) {
        const double field[8] = {sc.olx[k], sc.oly[k], sc.olz[k], 0, sc.ohx[k], sc.ohy[k], sc.ohz[k], 0};
        std::copy(field, field + 8, box4 + 8 * k);
    }
    n.box4 = box4;
}

// Per level: whether the lanes can take it (`ok`: the scene can), and its query but the batch.
void LaneModel::init_queries(const CollisionScene& sc, const Model& m, bool ok) {
    double* scratch = aligned64(scratch_store_);
    pending_index_.resize(lanes::kSieveChunk);
    pair_scratch_.reserve(m.levels.size());  // Query::pair_scratch points into each
    const SelfPairs& p = *sc.tested_pairs;
    for (std::size_t li = 0; li < m.levels.size(); ++li) {
        const Level& l = m.levels[li];
        const std::uint32_t pair_begin = sc.pairs_begin[li], pair_end = sc.pairs_end[li];
        bool level_is_ok = ok && l.body_begin <= l.body_end;
        for (std::uint32_t k = pair_begin; k < pair_end; ++k)
            level_is_ok = level_is_ok && p.a[k] >= l.body_begin && p.a[k] < l.body_end && p.b[k] >= l.body_begin &&
                          p.b[k] < l.body_end;
        for (std::uint32_t i = l.body_begin; i < l.body_end; ++i) level_is_ok = level_is_ok && m.bodies.frame[i] <= l.links;
        level_ok.push_back(level_is_ok);
        lanes::Query lq{};
        lq.base = static_cast<std::uint8_t>(l.base);
        lq.body_begin = l.body_begin, lq.body_end = l.body_end;
        lq.pair_begin = pair_begin, lq.pair_end = pair_end;
        std::vector<std::uint32_t> at;
        for (std::uint32_t k = pair_begin; k < pair_end && level_is_ok; ++k)
            for (const std::uint32_t i : {p.a[k], p.b[k]})
                at.push_back(static_cast<std::uint32_t>((i - l.body_begin) * lanes::kPerBody));
        pair_scratch_.push_back(std::move(at));
        lq.pair_scratch = pair_scratch_.back().data();
        lq.joint_offset = static_cast<std::uint32_t>(joint_offset(l.base));
        lq.reach = sc.reach[li].data();
        lq.fixed_clear = lanes::FixedClear::NotFixed;
        lq.stride = l.stride;
        lq.scratch = scratch;
        lq.pending_index = pending_index_.data();
        query.push_back(lq);
    }
}

}  // namespace qs
