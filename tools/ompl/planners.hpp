#pragma once
// OMPL's planners, each with a cheap count of its tree (read in a termination condition every
// iteration, for --memory-probe) and, for QRRT, access to the per-level planners that its
// MultiQuotient wrapper keeps protected: the wrapper has no per-level range or goal bias, so
// without this every level would keep OMPL's defaults (0.2 x its extent, 0.05) whatever the file
// says.
#include <cstddef>
#include <cstdint>
#include <vector>

#include <ompl/geometric/planners/quotientspace/QRRT.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>

namespace qs::ompl_bridge {

class CountingRrt final : public ompl::geometric::RRT {
public:
    using RRT::RRT;
    [[nodiscard]] std::size_t tree_size() const { return nn_ ? nn_->size() : 0; }
};

class CountingRrtConnect final : public ompl::geometric::RRTConnect {
public:
    using RRTConnect::RRTConnect;
    [[nodiscard]] std::size_t tree_size() const {
        return (tStart_ ? tStart_->size() : 0) + (tGoal_ ? tGoal_->size() : 0);
    }
};

// QuotientSpaceGraph's vertex RNG (boost::minstd_rand, never seeded by OMPL 1.5) is protected;
// a derived class may name it through a pointer to member.
struct VertexRngAccess : ompl::geometric::QuotientSpaceGraph {
    static RNGType& of(ompl::geometric::QuotientSpaceGraph& g) { return g.*(&VertexRngAccess::rng_boost); }
};

class CountingQrrt final : public ompl::geometric::QRRT {
public:
    explicit CountingQrrt(std::vector<ompl::base::SpaceInformationPtr>& levels) : ompl::geometric::QRRT(levels) {}

    // Before setup(): QRRTImpl::setup only fills in a range that is still 0.
    void configure(double range, double goal_bias) {
        for (auto* q : quotientSpaces_) {
            auto* level = static_cast<ompl::geometric::QRRTImpl*>(q);
            level->setRange(range);
            level->setGoalBias(goal_bias);
        }
    }
    // OMPL leaves every level's vertex RNG at the same default seed, so level k picks vertex
    // indices of level k-1 from the very stream level k-1 used on level k-2: the levels, growing
    // in lockstep, pick correlated vertices. This gives each level its own stream instead.
    void seed_vertex_rngs(std::uint32_t seed) {
        for (std::size_t k = 0; k < quotientSpaces_.size(); ++k)
            VertexRngAccess::of(*static_cast<ompl::geometric::QuotientSpaceGraph*>(quotientSpaces_[k]))
                .seed(static_cast<std::uint32_t>(seed * 2654435761u + 7919u * (k + 1)));
    }
    [[nodiscard]] double level_range(std::size_t k) const {
        return static_cast<const ompl::geometric::QRRTImpl*>(quotientSpaces_.at(k))->getRange();
    }
    [[nodiscard]] std::vector<std::size_t> level_sizes() const {
        std::vector<std::size_t> sizes;
        for (const auto* q : quotientSpaces_)
            sizes.push_back(static_cast<const ompl::geometric::QuotientSpaceGraph*>(q)->getNumberOfVertices());
        return sizes;
    }
    [[nodiscard]] std::size_t tree_size() const {
        std::size_t n = 0;
        for (const auto* q : quotientSpaces_)
            n += static_cast<const ompl::geometric::QuotientSpaceGraph*>(q)->getNumberOfVertices();
        return n;
    }
};

}  // namespace qs::ompl_bridge
