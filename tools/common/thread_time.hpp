#pragma once
// CPU time of the calling thread, for benchmarks: on a shared machine wall time also counts other
// processes' turns.
#include <ctime>

namespace qs {

[[nodiscard]] inline double thread_seconds() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace qs
