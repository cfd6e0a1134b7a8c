#include "tools/bench/jsonl.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "tools/common/atomic_file.hpp"

namespace qs::bench {

Expected<LogContents, std::string> read_log(const std::string& path) {
    LogContents out;
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        if (access(path.c_str(), F_OK) != 0) return out;
        return fail("cannot read " + path + ": " + std::strerror(errno));
    }
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str();
    std::size_t begin = 0;
    std::size_t line_no = 0;
    while (begin < text.size()) {
        const std::size_t nl = text.find('\n', begin);
        if (nl == std::string::npos) {
            out.torn_tail = true;
            break;
        }
        ++line_no;
        const std::string_view line(text.data() + begin, nl - begin);
        begin = nl + 1;
        out.valid_bytes = begin;
        if (line.empty()) continue;
        const auto j = nlohmann::json::parse(line, nullptr, false);
        if (j.is_discarded()) {
            out.warnings.push_back(path + ":" + std::to_string(line_no) + ": not JSON, skipped");
            continue;
        }
        auto r = record_from_json(j);
        if (!r) {
            out.warnings.push_back(path + ":" + std::to_string(line_no) + ": " + r.error() + ", skipped");
            continue;
        }
        out.runs.push_back(std::move(*r));
    }
    return out;
}

LogWriter::~LogWriter() {
    if (fd_ >= 0) close(fd_);
}

Expected<LogWriter, std::string> LogWriter::open(const std::string& path, std::uint64_t truncate_to, bool fresh) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC | (fresh ? O_TRUNC : 0), 0644);
    if (fd < 0) return fail("cannot open " + path + ": " + std::strerror(errno));
    LogWriter w;
    w.fd_ = fd;
    w.path_ = path;
    if (!fresh) {
        const off_t size = lseek(fd, 0, SEEK_END);
        if (size > static_cast<off_t>(truncate_to) && ftruncate(fd, static_cast<off_t>(truncate_to)) != 0)
            return fail("cannot cut the torn last line of " + path + ": " + std::strerror(errno));
    }
    return w;
}

Expected<void, std::string> LogWriter::append(const RunRecord& record) {
    const std::string line = to_json(record).dump() + '\n';
    // One write per line: with O_APPEND the line lands whole at the end (or, on a kill or a full
    // disk, as a torn tail that readers ignore).
    std::size_t done = 0;
    while (done < line.size()) {
        const ssize_t n = ::write(fd_, line.data() + done, line.size() - done);
        if (n < 0) {
            if (errno == EINTR) continue;
            return fail("cannot write " + path_ + ": " + std::strerror(errno));
        }
        done += static_cast<std::size_t>(n);
    }
    if (fsync(fd_) != 0) return fail("cannot sync " + path_ + ": " + std::strerror(errno));
    return {};
}

}  // namespace qs::bench
