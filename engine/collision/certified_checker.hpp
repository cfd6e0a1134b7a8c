#pragma once
// The planner's fine checker: FCL's verdicts at a fraction of FCL's cost.
//
// The planner re-checks every connected full-level path, and the shortcut path, at a tenth of the
// planning resolution so that what it returns passes `qsplan verify` (FCL at that resolution).
// With FCL alone that re-check was most of a short run's solve time (BENCHMARKS.md, "Versus
// OMPL", session 5). Here the native checker, on the model with every shape grown
// by kMargin, certifies configurations free: free there means at least kMargin clear of contact
// in exact geometry, and FCL agrees with the native checker everywhere outside a 1e-9 band of
// contact (tests/test_differential.cpp, 10^5 configurations of every bundled robot). Only what
// the grown model finds in collision goes to FCL, whose verdict is final. So every verdict is
// FCL's, as long as FCL errs by less than kMargin (1000 times that band); the configurations FCL
// decided are counted, for tests and diagnostics.
#include <cstdint>
#include <memory>
#include <span>

#include "engine/collision/collision.hpp"
#include "engine/collision/fcl_checker.hpp"
#include "engine/core/model.hpp"

namespace qs {

class CertifiedChecker {
public:
    static constexpr double kMargin = 1e-6;  // model units (metres)

    // `reference` and `model` must outlive the checker.
    CertifiedChecker(const Model& model, FclChecker& reference);
    ~CertifiedChecker();
    CertifiedChecker(CertifiedChecker&&) noexcept;
    CertifiedChecker& operator=(CertifiedChecker&&) noexcept;

    // As NativeChecker::first_collision, with FCL's verdicts.
    [[nodiscard]] std::int64_t first_collision(std::size_t level, std::span<const double> configs);
    [[nodiscard]] bool is_free(std::size_t level, const double* q) {
        return first_collision(level, {q, model_->levels[level].stride}) < 0;
    }

    [[nodiscard]] std::uint64_t checks() const { return checks_; }      // configurations decided
    [[nodiscard]] std::uint64_t referred() const { return referred_; }  // of which FCL decided

private:
    struct Grown;  // the grown model and its native checker, at a stable address
    const Model* model_;
    FclChecker* reference_;
    std::unique_ptr<Grown> grown_;
    std::uint64_t checks_ = 0, referred_ = 0;
};
static_assert(CollisionChecker<CertifiedChecker>);

}  // namespace qs
