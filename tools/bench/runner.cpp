#include "tools/bench/runner.hpp"

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <thread>
#include <vector>

namespace qs::bench {

namespace {

double now_s() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string clock_text(double s) {
    if (!(s >= 0) || s > 1e7) return "?";
    const auto t = static_cast<long>(s + 0.5);
    char buf[32];
    if (t >= 3600)
        std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
    else
        std::snprintf(buf, sizeof buf, "%ld:%02ld", t / 60, t % 60);
    return buf;
}

}  // namespace

PoolResult run_pool(std::span<const RunSpec> todo, unsigned jobs, const Execute& execute, const Finished& finished,
                    const std::atomic<bool>& stop, const std::function<void(std::size_t)>& progress) {
    PoolResult result;
    std::atomic<std::size_t> next{0};
    std::mutex m;
    std::condition_variable cv;
    std::size_t done = 0, running = 0;
    std::atomic<bool> failed{false};
    jobs = std::max(1u, std::min<unsigned>(jobs, static_cast<unsigned>(std::max<std::size_t>(todo.size(), 1))));
    const auto work = [&](unsigned worker) {
        for (;;) {
            if (stop.load() || failed.load()) break;
            const std::size_t i = next.fetch_add(1);
            if (i >= todo.size()) break;
            std::optional<RunRecord> r = execute(todo[i], worker);
            if (!r) continue;  // interrupted: not written, --resume runs it again
            std::lock_guard<std::mutex> lock(m);
            if (failed) break;
            if (!finished(std::move(*r))) failed.store(true);
            ++done;
            cv.notify_all();
        }
        std::lock_guard<std::mutex> lock(m);
        --running;
        cv.notify_all();
    };
    std::vector<std::thread> threads;
    running = jobs;
    for (unsigned w = 0; w < jobs; ++w) threads.emplace_back(work, w);
    {
        std::unique_lock<std::mutex> lock(m);
        while (running > 0) {
            cv.wait_for(lock, std::chrono::milliseconds(200));
            if (progress) progress(done);
        }
    }
    for (auto& t : threads) t.join();
    result.finished = done;
    result.stopped = stop.load() || failed.load();
    return result;
}

ProgressBar::ProgressBar(std::size_t total, std::size_t already_done) : total_(total), before_(already_done), t0_(now_s()) {}

void ProgressBar::update(std::size_t done_now) {
    const std::size_t done = before_ + done_now;
    const double now = now_s();
    // At most ten redraws a second, however short the runs; the last one always.
    if (now - last_ < 0.1 && done < total_) return;
    last_ = now;
    const double elapsed = now - t0_;
    const std::size_t left = total_ > done ? total_ - done : 0;
    const double eta = done_now > 0 ? elapsed / static_cast<double>(done_now) * static_cast<double>(left) : -1;
    constexpr int kBar = 30;
    const int filled = total_ ? static_cast<int>(kBar * static_cast<double>(done) / static_cast<double>(total_)) : kBar;
    std::string bar(static_cast<std::size_t>(kBar), ' ');
    for (int i = 0; i < filled && i < kBar; ++i) bar[static_cast<std::size_t>(i)] = '=';
    if (filled < kBar) bar[static_cast<std::size_t>(filled)] = '>';
    char line[160];
    std::snprintf(line, sizeof line, "\r[%s] %zu/%zu  elapsed %s  left ~%s", bar.c_str(), done, total_, clock_text(elapsed).c_str(),
                  eta < 0 ? "?" : clock_text(eta).c_str());
    std::string text = line;
    const std::size_t w = text.size();
    if (w < width_) text += std::string(width_ - w, ' ');
    width_ = w;
    std::fputs(text.c_str(), stderr);
    std::fflush(stderr);
}

void ProgressBar::finish() {
    std::fputs("\n", stderr);
    std::fflush(stderr);
}

}  // namespace qs::bench
