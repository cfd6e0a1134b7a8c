#pragma once
// The FCL reference checker: a CollisionChecker (engine/core/checker.hpp) with the queries of
// NativeChecker (engine/collision/collision.hpp) besides, built on FCL 0.7 with libccd, for the
// differential test, `--checker fcl` and the benchmarks. FCL and Eigen stay behind the Impl so
// that including this header costs nothing.
#include <cstdint>
#include <memory>
#include <optional>
#include <span>

#include "engine/collision/collision.hpp"
#include "engine/core/model.hpp"

namespace qs {

// FCL's narrow-phase GJK implementation (CollisionRequest::gjk_solver_type).
enum class FclSolver : std::uint8_t { Libccd, Indep };

class FclChecker {
public:
    // The default solver is the one the differential test trusts; see fcl_checker.cpp.
    explicit FclChecker(const Model& model) : FclChecker(model, default_solver) {}
    FclChecker(const Model& model, FclSolver solver);
    ~FclChecker();
    FclChecker(FclChecker&&) noexcept;
    FclChecker& operator=(FclChecker&&) noexcept;

    static const FclSolver default_solver;

    [[nodiscard]] std::int64_t first_collision(std::size_t level, std::span<const double> configs);
    [[nodiscard]] bool is_free(std::size_t level, const double* q) {
        return first_collision(level, {q, model_->levels[level].stride}) < 0;
    }
    // As NativeChecker::collisions: in_collision[i] for each configuration; how many collide.
    std::size_t collisions(std::size_t level, std::span<const double> configs, std::span<std::uint8_t> in_collision);
    [[nodiscard]] std::optional<Contact> find_contact(std::size_t level, const double* q);

    // FCL's distance between the configuration's bodies and the obstacles and between its
    // self-collision pairs: the smallest of them (0 in contact; +inf with nothing to measure).
    // The reference for the native clearance query (engine/collision/clearance.hpp): FCL's
    // broad phase over the obstacles, GJK (the checker's solver, tolerance 1e-9) per pair.
    [[nodiscard]] double distance(std::size_t level, const double* q);
    [[nodiscard]] std::uint64_t checks() const { return checks_; }

private:
    struct Impl;
    const Model* model_;
    std::unique_ptr<Impl> impl_;
    std::uint64_t checks_ = 0;
};
static_assert(CollisionChecker<FclChecker>);

}  // namespace qs
