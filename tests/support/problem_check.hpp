#pragma once
// An independent re-check of configurations and paths of a GenProblem (problem_gen.hpp): its own
// forward kinematics (T_j = T_{j-1} * next_{j-1} * R(axis_j, q_j), docs/qs-language.md) and FCL
// shapes built from the generator's description, never from the compiled Model or
// engine/kinematics. Configurations are in qsplan's storage layout (engine/core/model.hpp: base
// x y [z], theta or qx qy qz qw, then the movable joints).
//
// A path is checked segment by segment along the planner's interpolation (joints linearly,
// continuous joints and SE(2) headings the short way, SO(3) by slerp), by conservative
// advancement: from each state the next is as far as a lower bound of every pair's clearance
// allows given a bound on how far any body point moves, and never further than kDenseStep x the
// world's diagonal of body displacement. So the free stretches between checked states are proven
// free (down to that floor), and a thin penetration between the planner's own states is seen.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tests/support/problem_gen.hpp"

namespace qs::gen {

inline constexpr double kDenseStep = 1e-4;  // of the world's diagonal, body displacement

class ProblemChecker {
public:
    explicit ProblemChecker(const GenProblem& p);
    ~ProblemChecker();
    ProblemChecker(const ProblemChecker&) = delete;
    ProblemChecker& operator=(const ProblemChecker&) = delete;

    // Storage coordinates of the problem's written start / goal (rpy -> quaternion, angles of
    // SE(2) and continuous joints wrapped into [-pi, pi)).
    [[nodiscard]] std::vector<double> storage(const std::vector<double>& written) const;
    [[nodiscard]] std::size_t stride() const;

    // Empty when q is within limits and bounds and free; else what is wrong.
    [[nodiscard]] std::string check_state(const double* q);
    // A lower bound on the clearance of q over every checked pair (negative or 0 in collision).
    [[nodiscard]] double clearance(const double* q);
    // Whether two storage configurations are the same point (joints within 1e-9, angles and
    // quaternions up to wrap and sign).
    [[nodiscard]] bool same(const double* a, const double* b, double tol = 1e-9) const;

    // Empty when the path (waypoints back to back) starts at start, ends at goal and every
    // state along it is free and within limits; else what is wrong and where.
    [[nodiscard]] std::string check_path(const std::vector<double>& path, const std::vector<double>& start,
                                         const std::vector<double>& goal);
    [[nodiscard]] std::uint64_t states_checked() const { return states_; }

    // Diagnosis only: interpolate revolute joints whose limits span a whole turn the short way,
    // as a planner that mistakes them for continuous joints would (so that a failure can be told
    // to come from that mistake). Off by default: the docs say such joints move linearly.
    void wrap_full_turns(bool on);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
    std::uint64_t states_ = 0;
};

}  // namespace qs::gen
