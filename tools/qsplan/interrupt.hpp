#pragma once
// SIGINT / SIGTERM for every subcommand: the first signal sets a flag that planners poll (they
// stop within one iteration); a second one ends the process at once with status 130.
#include <atomic>

namespace qs::cli {

// Installs the handlers (idempotent) and returns the flag they set.
const std::atomic<bool>& install_interrupt_handlers();

inline constexpr int kInterruptedStatus = 130;

}  // namespace qs::cli
