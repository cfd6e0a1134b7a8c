#pragma once
// The native clearance query: lower bounds on how far a configuration's bodies are from the
// obstacles and from each other, for certifying motions (engine/planner/certify.hpp).
//
// Contract. For configuration q of a level, bound() writes for every body i of the level
//   body_out[i] <= min(cap_body[i], dist(body i, nearest obstacle))
// and for every self-collision pair p of the level (Model::self_pairs, the non-adjacent pairs)
//   pair_out[p] <= min(cap_pair[p], dist(the pair's two bodies)),
// each equal to that minimum up to the rounding allowance below. A body whose distance to an
// obstacle cannot be below its cap (bounding balls) is not measured against it: the caps are how
// a caller says how much clearance it needs, and most pairs are settled by the balls alone.
//
// Rounding. Distances come from shape_distance's exact formulas in double precision. Coordinates
// are at most S in magnitude (S: the world's largest bound, at least 1); the squared core distance
// is computed to within 1e-12 S^2 and the kinematics puts points within 1e-12 S of their exact
// places, with orders of magnitude to spare. So each bound is
//   sqrt(max(0, d^2 - 1e-12 S^2)) - radii - 1e-12 S,
// never above the exact distance, and within 5e-7 S / d + 1e-12 S of it.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "engine/collision/narrowphase.hpp"
#include "engine/core/model.hpp"

namespace qs {

// The pair nearest to contact at a configuration, for reports.
struct NearestPair {
    double distance = INFINITY;  // its lower bound
    std::uint32_t body = 0;      // a body of the model
    bool self = false;           // against another body, else an obstacle
    std::uint32_t other = 0;     // the other body, or the obstacle (boxes, spheres, capsules in turn)
};

class NativeClearance {
public:
    explicit NativeClearance(const Model& model);  // `model` outlives the query

    // Before the states of one edge of `level` from configuration a: body i will only ask about
    // obstacles that come within reach[i] of it at a (and pair p about its pair if within
    // pair_reach[p]), so every other one is left out of bound() until the next prepare. A
    // caller passes reach = the most its caps can be plus the most the body can move along the
    // edge (engine/planner/certify.hpp). Without prepare, bound() considers everything.
    void prepare(std::size_t level, const double* a, std::span<const double> reach, std::span<const double> pair_reach);

    void bound(std::size_t level, const double* q, std::span<const double> cap_body, std::span<double> body_out,
               std::span<const double> cap_pair, std::span<double> pair_out);

    // The nearest pair of all (no caps).
    [[nodiscard]] NearestPair nearest(std::size_t level, const double* q);

    // "l3 and box shelf_top", "l2 and l5".
    [[nodiscard]] std::string describe(const NearestPair& p) const;

    [[nodiscard]] std::uint64_t states() const { return states_; }        // configurations measured
    [[nodiscard]] std::uint64_t exact_pairs() const { return exact_; }    // pair distances computed
    [[nodiscard]] double allowance() const { return linear_; }           // the 1e-12 S term

private:
    void place(std::size_t level, const double* q);
    [[nodiscard]] double lower(const np::Shape& a, const np::Shape& b, double above);
    // A cheap lower bound on body k's distance to obstacle o: the body's centre to the box less
    // the body's radius for boxes (walls are too big for balls), the two balls otherwise.
    [[nodiscard]] double quick(std::size_t k, std::size_t o) const;
    // The balls of the level's bodies i and j (level-local): a lower bound on their distance.
    [[nodiscard]] double pair_ball(std::size_t i, std::size_t j) const;
    // Whether quick(k, o) >= best (the pair cannot come nearer than best), more cheaply.
    [[nodiscard]] bool settled(std::size_t k, std::size_t o, double best) const;

    const Model* model_;
    std::vector<np::Shape> obstacles_;
    std::vector<double> obstacle_radius_;
    std::vector<std::string> obstacle_name_;
    std::vector<Pose> frames_, poses_;
    std::vector<np::Shape> bodies_;        // the level's bodies at the last configuration
    std::vector<double> body_radius_;
    // prepare()'s candidates: body k's obstacles are candidate_[begin_[k] .. begin_[k + 1]),
    // nearest at a first; pairs kept, per pair of the level. prepared_: for which level.
    std::vector<std::uint32_t> candidate_, begin_;
    std::vector<std::uint8_t> pair_kept_;
    std::vector<double> key_;
    std::int64_t prepared_ = -1;
    double squared_ = 0, linear_ = 0;      // the rounding allowances
    std::uint64_t states_ = 0, exact_ = 0;
};

}  // namespace qs
