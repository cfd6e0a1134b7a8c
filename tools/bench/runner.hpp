#pragma once
// The bench's worker pool: `jobs` threads take the runs in order (one atomic counter), each
// with its own worker index for its own checkers; finished runs are handed to `finished` one at
// a time (under a lock), in completion order. When `stop` is set no new run starts and the
// running ones end early (the executor returns no record for an interrupted run).
#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>

#include "tools/bench/record.hpp"

namespace qs::bench {

using Execute = std::function<std::optional<RunRecord>(const RunSpec& spec, unsigned worker)>;
// Returns false to stop the bench (e.g. the log could not be written).
using Finished = std::function<bool(RunRecord&& record)>;

struct PoolResult {
    std::size_t finished = 0;
    bool stopped = false;  // by `stop` or by `finished` returning false
};

// `progress`, when given, is called from the calling thread about five times a second and after
// every finished run with the count finished so far.
[[nodiscard]] PoolResult run_pool(std::span<const RunSpec> todo, unsigned jobs, const Execute& execute,
                                  const Finished& finished, const std::atomic<bool>& stop,
                                  const std::function<void(std::size_t done)>& progress = {});

// "[=====>     ] 12/40  elapsed 0:12  left ~0:35" on stderr, redrawn in place.
class ProgressBar {
public:
    ProgressBar(std::size_t total, std::size_t already_done);
    void update(std::size_t done_now);
    void finish();

private:
    std::size_t total_, before_;
    double t0_, last_ = 0;
    std::size_t width_ = 0;
};

}  // namespace qs::bench
