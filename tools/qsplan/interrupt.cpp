#include "tools/qsplan/interrupt.hpp"

#include <csignal>
#include <unistd.h>

namespace qs::cli {

namespace {

std::atomic<bool> g_stop{false};
std::atomic<int> g_signals{0};
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free,
              "the signal handler needs lock-free atomics");

extern "C" void qs_on_stop_signal(int) {
    g_stop.store(true);
    if (g_signals.fetch_add(1) >= 1) _exit(kInterruptedStatus);
}

}  // namespace

const std::atomic<bool>& install_interrupt_handlers() {
    struct sigaction sa {};
    sa.sa_handler = qs_on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
    return g_stop;
}

}  // namespace qs::cli
