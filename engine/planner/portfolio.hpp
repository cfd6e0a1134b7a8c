#pragma once
// Restarts and the sequence portfolio (`restart luby UNIT`, `sequence auto`). A portfolio run is
// a list of plain QRRT runs ("jobs"), job j being restart r = j / C of candidate c = j % C (C
// candidates): candidate c's sequence, seed restart_seed(seed, r) and an iteration budget of
// luby_budget(r, unit) (engine/planner/restart.hpp), or no budget without restarts (then there
// is one job per candidate). Every job starts afresh: a restart forgets its trees, which is what
// turns a stalled run into a short one. All candidates share one Luby schedule, so each gets the
// same budget in turn; the time and iteration limits of `settings` hold for the whole run.
//
// One thread: the jobs run in order and the first that solves is the result, so the result is a
// function of the seed (bit-identical path, same restart and candidate) as long as the iteration
// limit rather than the time limit ends the search.
// N threads: each takes the next job in the same order (one atomic counter), with its own
// checkers over the shared read-only model. The first job whose full level connects wins: a
// watching loop (polling every 0.1 ms) raises the other threads' stop flags, which their jobs
// check every iteration (Qrrt's `stop`), so they end within an iteration while the winner
// shortcuts its path. Which job wins then depends on timing, so the
// result is no longer a function of the seed; what stays deterministic is each job: the winner's
// path is bit-identical to the one its (candidate, restart, seed) gives on one thread, and the
// result names all three, so it can be replayed (`--sequence NAME --seed RUN_SEED`).
#include <atomic>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "engine/core/model.hpp"
#include "engine/planner/qrrt.hpp"

namespace qs {

// The Luby unit `sequence auto` restarts with when the problem sets none (iterations): chosen by
// measurement (EXPERIMENTS.md, "auto against the best, the mean and the trivial sequence").
inline constexpr std::uint64_t kAutoRestartUnit = 3000;

// One QRRT run of sequence `seq` with `settings` on `worker`'s checkers (worker < threads),
// stopping as Interrupted once `stop` is set and setting `solved` (when given) the moment the
// full level has its path (plan_qrrt's last two arguments). Called once per job.
using PlanJob = std::function<PlanResult(unsigned worker, const Sequence& seq, const Settings& settings,
                                         const std::atomic<bool>* stop, std::atomic<bool>* solved)>;

struct PortfolioResult {
    // The winning job's run (the last job's when none solved), except that time_s, iterations,
    // collision_checks and simplify_checks cover every job.
    PlanResult plan;
    std::uint32_t candidate = 0;  // the winner's index into the candidates
    std::uint64_t restart = 0;    // the winner's restart index
    std::uint64_t run_seed = 0;   // the seed that job planned with
    std::uint64_t jobs = 0;       // jobs started
    // Threads only: from the first connection to the last other thread's end (0 without one).
    double stop_latency_s = 0;
};

// The restart schedule of `settings` (RestartKind::Unset counts as None) over `candidates`
// (non-empty, each accepted by check_sequence) on `threads` threads (0 counts as 1). `stop`,
// when given, ends the whole run as Interrupted.
[[nodiscard]] PortfolioResult plan_portfolio(std::span<const Sequence> candidates, const Settings& settings,
                                             unsigned threads, const PlanJob& job, const std::atomic<bool>* stop = nullptr);

}  // namespace qs
