#pragma once
// runs.jsonl: the bench's append-only log, one finished run per line. Each line goes out in one
// write(2) on an O_APPEND descriptor followed by fsync, so a bench killed at any moment leaves
// whole lines and at most one torn last line, which reading ignores and resuming cuts off.
// (The one output file that is not written through tools/common/atomic_file.hpp.)
#include <cstdint>
#include <string>
#include <vector>

#include "tools/common/atomic_file.hpp"
#include "engine/core/expected.hpp"
#include "tools/bench/record.hpp"

namespace qs::bench {

struct LogContents {
    std::vector<RunRecord> runs;
    std::uint64_t valid_bytes = 0;  // end of the last whole line
    bool torn_tail = false;         // bytes after it: a line cut short by a kill
    std::vector<std::string> warnings;  // whole lines that did not parse (skipped)
};

// A missing file reads as empty.
[[nodiscard]] Expected<LogContents, std::string> read_log(const std::string& path);

class LogWriter {
public:
    LogWriter() = default;
    ~LogWriter();
    LogWriter(const LogWriter&) = delete;
    LogWriter& operator=(const LogWriter&) = delete;
    LogWriter(LogWriter&& other) noexcept : fd_(other.fd_), path_(std::move(other.path_)) { other.fd_ = -1; }

    // Opens for appending; `truncate_to` cuts the file there first (resume: drop a torn tail),
    // `fresh` empties it (a new bench).
    [[nodiscard]] static Expected<LogWriter, std::string> open(const std::string& path, std::uint64_t truncate_to,
                                                              bool fresh);
    [[nodiscard]] Expected<void, std::string> append(const RunRecord& record);

private:
    int fd_ = -1;
    std::string path_;
};

}  // namespace qs::bench
