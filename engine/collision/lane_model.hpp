#pragma once
// The scene in the lane path's plain form (collision_lanes.hpp): a function of the scene alone,
// built once beside it. It owns the arrays lanes::Model points into, a lanes::Query per level with
// everything but the batch filled in (so that a call of a few configurations does not pay for
// its set-up), and the lanes' scratch. The callbacks back into the scalar exact tests get the
// scene as their context.
#include <cstdint>
#include <vector>

#include "engine/collision/collision_lanes.hpp"
#include "engine/collision/scene.hpp"

namespace qs {

struct LaneModel {
    LaneModel(const CollisionScene& sc, const Model& m);
    LaneModel(const LaneModel&) = delete;
    LaneModel& operator=(const LaneModel&) = delete;

    lanes::Model model{};  // its fixed base pose is written per call (the checker's lane_batch)
    std::vector<std::uint8_t> level_ok;  // per level: the lane path can take it
    std::vector<lanes::Query> query;     // per level

private:
    std::vector<lanes::Step> steps_;
    std::vector<lanes::Body> bodies_;
    std::vector<lanes::Obstacle> obstacles_;
    std::vector<double> scratch_store_;  // lanes::Query::scratch, 64-byte aligned inside
    std::vector<double> box_store_;      // lanes::Model::boxes, 64-byte aligned inside
    std::vector<double> box4_store_;     // lanes::Near::box4, 64-byte aligned inside
    // Per class, near_cells' items with each cell's list ordered by the signed distance of its
    // obstacles from the cell's centre, nearest first (lanes::Near::Lists::items): a lane that
    // collides meets its obstacle sooner. Only which obstacle is tried first changes.
    std::vector<std::vector<std::uint16_t>> near_items_;
    std::vector<std::vector<std::uint32_t>> pair_scratch_;  // per level: lanes::Query::pair_scratch
    std::vector<std::uint32_t> pending_index_;              // lanes::Query::pending_index

    void init_linear_boxes(const CollisionScene& sc);
    void init_near(const CollisionScene& sc);
    void init_queries(const CollisionScene& sc, const Model& m, bool ok);
};

}  // namespace qs
