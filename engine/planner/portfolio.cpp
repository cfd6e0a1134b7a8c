#include "engine/planner/portfolio.hpp"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "engine/planner/restart.hpp"

namespace qs {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Job j of the schedule: which candidate, which restart, its seed and budget (0: none).
struct Job {
    std::uint32_t candidate = 0;
    std::uint64_t restart = 0, seed = 0, budget = 0;
};

struct Schedule {
    std::size_t candidates = 1;
    bool restarts = false;
    std::uint64_t unit = 0, seed = 0;

    // Without restarts there is one job per candidate; with them, no end.
    [[nodiscard]] bool exists(std::uint64_t j) const { return restarts || j < candidates; }
    [[nodiscard]] Job at(std::uint64_t j) const {
        Job job;
        job.candidate = static_cast<std::uint32_t>(j % candidates);
        job.restart = j / candidates;
        job.seed = restarts ? restart_seed(seed, job.restart) : seed;
        job.budget = restarts ? luby_budget(job.restart, unit) : 0;
        return job;
    }
};

// The settings one job plans with: its seed, the time left, its budget cut to the iterations
// left (`left` 0: no iteration limit). No restarts inside a job.
Settings job_settings(const Settings& base, const Job& job, double time_left, std::uint64_t left) {
    Settings s = base;
    s.seed = job.seed;
    s.time_limit = time_left;
    std::uint64_t limit = job.budget;
    if (left > 0) limit = limit == 0 ? left : std::min(limit, left);
    s.iteration_limit = limit;
    s.restart = RestartKind::None;
    return s;
}

// Sums of every job, kept apart from the winner's own figures.
struct Totals {
    std::uint64_t iterations = 0, checks = 0, simplify_checks = 0, jobs = 0;

    void add(const PlanResult& r) {
        iterations += r.iterations;
        checks += r.collision_checks;
        simplify_checks += r.simplify_checks;
        ++jobs;
    }
};

void finish(PortfolioResult& out, const Totals& t, Clock::time_point t0) {
    out.plan.iterations = t.iterations;
    out.plan.collision_checks = t.checks;
    out.plan.simplify_checks = t.simplify_checks;
    out.jobs = t.jobs;
    out.plan.time_s = seconds_since(t0);
}

PortfolioResult run_one_thread(std::span<const Sequence> candidates, const Settings& settings, const Schedule& sched,
                               const PlanJob& job, const std::atomic<bool>* stop) {
    const auto t0 = Clock::now();
    PortfolioResult out;
    Totals totals;
    StopReason why = StopReason::TimeLimit;
    for (std::uint64_t j = 0; sched.exists(j); ++j) {
        if (stop && stop->load(std::memory_order_relaxed)) { why = StopReason::Interrupted; break; }
        const double time_left = settings.time_limit - seconds_since(t0);
        if (!(time_left > 0)) { why = StopReason::TimeLimit; break; }
        std::uint64_t left = 0;
        if (settings.iteration_limit > 0) {
            if (totals.iterations >= settings.iteration_limit) { why = StopReason::IterationLimit; break; }
            left = settings.iteration_limit - totals.iterations;
        }
        const Job jb = sched.at(j);
        PlanResult r = job(0, candidates[jb.candidate], job_settings(settings, jb, time_left, left), stop, nullptr);
        totals.add(r);
        out.candidate = jb.candidate;
        out.restart = jb.restart;
        out.run_seed = jb.seed;
        const StopReason s = r.stop;
        out.plan = std::move(r);
        if (out.plan.solved) break;
        if (s == StopReason::Interrupted || s == StopReason::TimeLimit) { why = s; break; }
        why = StopReason::IterationLimit;  // the job's budget or the whole run's limit
    }
    if (!out.plan.solved) out.plan.stop = why;
    finish(out, totals, t0);
    return out;
}

PortfolioResult run_threads(std::span<const Sequence> candidates, const Settings& settings, const Schedule& sched,
                            unsigned threads, const PlanJob& job, const std::atomic<bool>* stop) {
    const auto t0 = Clock::now();
    std::atomic<std::uint64_t> next{0};
    // Each thread's job stops on its own flag, so that a winner can go on shortcutting while
    // the others stop; a job raises its thread's `connected` flag the moment its full level has
    // a path, and the watching loop below then stops every other thread.
    const std::unique_ptr<std::atomic<bool>[]> halt(new std::atomic<bool>[threads]);
    const std::unique_ptr<std::atomic<bool>[]> connected(new std::atomic<bool>[threads]);
    const std::unique_ptr<std::atomic<bool>[]> running(new std::atomic<bool>[threads]);
    std::vector<Clock::time_point> ended(threads);  // when each thread left its last job
    for (unsigned w = 0; w < threads; ++w) {
        halt[w] = false;
        connected[w] = false;
        running[w] = true;
    }
    // Iterations handed out to jobs, never more than the limit (a job returns what it left).
    std::atomic<std::uint64_t> claimed{0};
    std::mutex mutex;
    PortfolioResult out;
    Totals totals;
    bool have_winner = false, have_any = false, iterations_out = false;
    std::atomic<bool> won{false};
    std::mutex exit_mutex;
    std::condition_variable exited;
    const auto worker = [&](unsigned w) {
        for (;;) {
            if (halt[w].load(std::memory_order_relaxed) || won.load()) break;
            const std::uint64_t j = next.fetch_add(1);
            if (!sched.exists(j)) break;
            const double time_left = settings.time_limit - seconds_since(t0);
            if (!(time_left > 0)) break;
            const Job jb = sched.at(j);
            std::uint64_t take = 0;
            if (settings.iteration_limit > 0) {
                std::uint64_t c = claimed.load();
                do {
                    if (c >= settings.iteration_limit) break;
                    const std::uint64_t left = settings.iteration_limit - c;
                    take = jb.budget == 0 ? left : std::min(jb.budget, left);
                } while (!claimed.compare_exchange_weak(c, c + take));
                if (c >= settings.iteration_limit) {
                    std::lock_guard<std::mutex> lock(mutex);
                    iterations_out = true;
                    break;
                }
            }
            Job capped = jb;
            if (take > 0) capped.budget = take;
            PlanResult r = job(w, candidates[jb.candidate], job_settings(settings, capped, time_left, 0), &halt[w], &connected[w]);
            if (take > 0) claimed.fetch_sub(take - std::min(take, r.iterations));
            std::lock_guard<std::mutex> lock(mutex);
            totals.add(r);
            if (have_winner) continue;
            const bool solved = r.solved;
            if (solved || !have_any || r.stop != StopReason::Interrupted) {
                out.candidate = jb.candidate;
                out.restart = jb.restart;
                out.run_seed = jb.seed;
                out.plan = std::move(r);
                have_any = true;
            }
            if (solved) {
                have_winner = true;
                won.store(true);  // no thread takes another job
            }
        }
        ended[w] = Clock::now();
        {
            // Under the lock, so that the watcher cannot miss the notification between its test and its wait.
            std::lock_guard<std::mutex> lock(exit_mutex);
            running[w].store(false);
        }
        exited.notify_all();
    };
    std::vector<std::thread> pool;
    pool.reserve(threads);
    for (unsigned w = 0; w < threads; ++w) pool.emplace_back(worker, w);
    // The watcher: the caller's stop and a connected job reach the others' flags within a poll.
    bool interrupted = false;
    int first = -1;  // the thread whose job connected first
    Clock::time_point halted_at{};
    const auto still_running = [&] {
        unsigned n = 0;
        for (unsigned w = 0; w < threads; ++w) n += running[w].load() ? 1 : 0;
        return n;
    };
    for (;;) {
        const unsigned alive = still_running();
        if (alive == 0) break;
        if (stop && !interrupted && stop->load(std::memory_order_relaxed)) {
            interrupted = true;
            for (unsigned w = 0; w < threads; ++w) halt[w].store(true);
        }
        for (unsigned w = 0; first < 0 && w < threads; ++w)
            if (connected[w].load()) {
                first = static_cast<int>(w);
                halted_at = Clock::now();
                for (unsigned v = 0; v < threads; ++v)
                    if (v != w) halt[v].store(true);
            }
        // Woken at once when a thread ends (a short run should not wait out a poll); else 0.1 ms.
        std::unique_lock<std::mutex> lock(exit_mutex);
        exited.wait_for(lock, std::chrono::microseconds(100), [&] { return still_running() < alive; });
    }
    for (auto& t : pool) t.join();
    if (first >= 0) {
        for (unsigned w = 0; w < threads; ++w)
            if (static_cast<int>(w) != first)
                out.stop_latency_s = std::max(out.stop_latency_s, std::chrono::duration<double>(ended[w] - halted_at).count());
    }
    if (!out.plan.solved)
        out.plan.stop = interrupted ? StopReason::Interrupted : iterations_out ? StopReason::IterationLimit : StopReason::TimeLimit;
    finish(out, totals, t0);
    return out;
}

}  // namespace

PortfolioResult plan_portfolio(std::span<const Sequence> candidates, const Settings& settings, unsigned threads,
                               const PlanJob& job, const std::atomic<bool>* stop) {
    assert(!candidates.empty());
    Schedule sched;
    sched.candidates = candidates.size();
    sched.restarts = settings.restart == RestartKind::Luby && settings.restart_unit > 0;
    sched.unit = settings.restart_unit;
    sched.seed = settings.seed;
    // Without restarts a thread beyond the candidates would have no job.
    if (!sched.restarts) threads = static_cast<unsigned>(std::min<std::size_t>(std::max(1u, threads), candidates.size()));
    if (threads <= 1) return run_one_thread(candidates, settings, sched, job, stop);
    return run_threads(candidates, settings, sched, threads, job, stop);
}

}  // namespace qs
