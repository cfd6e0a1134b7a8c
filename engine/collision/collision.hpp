#pragma once
// The native batched collision checker: forward kinematics fused with robot-vs-obstacle and
// self-collision tests, over configurations stored back to back (a level's stride each).
// A CollisionChecker (engine/core/checker.hpp), as are the FCL reference
// (engine/collision/fcl_checker.hpp) and the certified checker built on both.
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include "engine/core/checker.hpp"
#include "engine/core/model.hpp"
#include "engine/core/simd.hpp"

namespace qs {

// What a configuration hits. Obstacles are numbered boxes first, then spheres, then capsules.
struct Contact {
    bool self = false;
    std::uint32_t body = 0;   // a body of the level (index into Model::bodies)
    std::uint32_t other = 0;  // obstacle number, or the other body when `self`
};

// "body l3 hits box upper" / "body l2 hits body l5 (self-collision)"; round obstacles are
// "disk" in a plane world and "sphere" in space, as the .qs file calls them.
[[nodiscard]] std::string describe(const Model& model, const Contact& contact);

class NativeChecker {
public:
    // Batches of two or more configurations go through the lane path (scenes of at most 64
    // obstacles, and spatial scenes whose NearCells fit) of default_simd(), collisions()'s of
    // default_simd_every(): the same verdicts as the scalar path, several configurations per
    // instruction. Self pairs that can never touch with every joint within its limits
    // (engine/collision/self_pairs.hpp) are proven so here and not tested: the verdicts are those of the
    // model's configurations, whose joints stay within their limits.
    explicit NativeChecker(const Model& model);
    ~NativeChecker();
    NativeChecker(NativeChecker&&) noexcept;
    NativeChecker& operator=(NativeChecker&&) noexcept;

    // Index of the first configuration in `configs` (level stride each) that is in collision,
    // or -1 when all are free. Stops at the first hit.
    [[nodiscard]] std::int64_t first_collision(std::size_t level, std::span<const double> configs);
    [[nodiscard]] bool is_free(std::size_t level, const double* q) {
        return first_collision(level, {q, model_->levels[level].stride}) < 0;
    }
    // A verdict for every configuration in `configs`: in_collision[i] is 1 when configuration i
    // collides, else 0 (in_collision holds at least as many entries). Returns how many collide.
    // The same verdicts as first_collision; a batch of independent samples costs less this way,
    // since no hit ends the batch and lanes beside a hit are not computed again.
    std::size_t collisions(std::size_t level, std::span<const double> configs, std::span<std::uint8_t> in_collision);
    // The first contact found, for diagnostics (slow path, not for planning).
    [[nodiscard]] std::optional<Contact> find_contact(std::size_t level, const double* q);

    // The lane path's instruction set (Scalar: every configuration on its own), for
    // first_collision and collisions() alike; false, and no change, when the CPU lacks it. Tests
    // force each one in turn. By default first_collision runs default_simd() and collisions()
    // default_simd_every().
    bool set_simd(SimdIsa isa);
    [[nodiscard]] SimdIsa simd() const;
    [[nodiscard]] SimdIsa simd_every() const;

    // Configurations checked so far.
    [[nodiscard]] std::uint64_t checks() const { return checks_; }

private:
    struct Impl;
    const Model* model_;
    std::unique_ptr<Impl> impl_;
    std::uint64_t checks_ = 0;
};
static_assert(CollisionChecker<NativeChecker>);

}  // namespace qs
