#pragma once
// One generated problem through the whole pipeline (text -> compile -> plan) with every property
// of issue 15 checked: it compiles; print, parse and compile give the same model; the compiled
// start and goal are the generator's; every level's projected goal passes its own goal test; the
// engine's checkers agree that start and goal are free; every returned path starts at the start,
// ends at the goal and passes the dense independent re-check (problem_check.hpp); the same seed
// gives the same path; and, in an empty world, the problem is solved.
#include <cstdint>
#include <string>
#include <vector>

#include "tests/support/problem_gen.hpp"

namespace qs::gen {

struct RunOptions {
    bool require_solved = false;  // the obstacle-free property
    bool repeat = false;          // plan twice and compare the paths bit for bit
};

struct RunOutcome {
    std::string failure;          // empty: every property held
    std::string property;         // short name of the failed property, for campaign counts
    bool solved = false;
    std::uint64_t iterations = 0, dense_states = 0;
    std::size_t waypoints = 0;
};

[[nodiscard]] RunOutcome run_problem(const GenProblem& p, const std::string& text, const RunOptions& options);

// Writes `text` to DIR/NAME.qs (DIR created) and returns the path written, or "" on failure.
[[nodiscard]] std::string keep_failure(const std::string& dir, const std::string& name, const std::string& text);

// The number in QS_TEST_SCALE (1 when unset or unreadable).
[[nodiscard]] double test_scale();
// max(1, round(n * test_scale())).
[[nodiscard]] long scaled(long n);

}  // namespace qs::gen
