#include "tools/common/atomic_file.hpp"

#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace qs {

namespace {

// Every message names the user's PATH, never the temporary file beside it.
std::string failure(const std::string& what, const std::string& path, int err) {
    return "cannot " + what + " " + path + ": " + std::strerror(err);
}

bool write_all(int fd, std::string_view contents, int& err) {
    std::size_t done = 0;
    while (done < contents.size()) {
        const ssize_t n = ::write(fd, contents.data() + done, contents.size() - done);
        if (n < 0) {
            if (errno == EINTR) continue;
            err = errno;
            return false;
        }
        done += static_cast<std::size_t>(n);
    }
    return true;
}

// A character device or a FIFO (`--out /dev/null`, `--out /dev/stdout`, a pipe): there is no
// file to replace, so the text goes straight in. Renaming a regular file over it instead would
// destroy the node (as root, /dev/null itself).
Expected<void, std::string> write_directly(const std::string& path, std::string_view contents) {
    int fd;
    do fd = ::open(path.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
    while (fd < 0 && errno == EINTR);
    if (fd < 0) return fail(failure("open", path, errno));
    int err = 0;
    if (!write_all(fd, contents, err)) {
        ::close(fd);
        return fail(failure("write", path, err));
    }
    if (::close(fd) != 0 && errno != EINTR) return fail(failure("write", path, errno));
    return {};
}

// The directory part of `path` ("." for a bare name), to flush the rename.
std::string directory_of(const std::string& path) {
    const auto slash = path.rfind('/');
    if (slash == std::string::npos) return ".";
    return slash == 0 ? "/" : path.substr(0, slash);
}

}  // namespace

Expected<void, std::string> write_file_atomically(const std::string& path, std::string_view contents) {
    // What is there now decides how to write: nothing or a regular file is replaced whole; a
    // symbolic link to a regular file keeps the link and replaces its target.
    std::string target = path;
    struct stat st {};
    const bool exists = ::stat(path.c_str(), &st) == 0;
    if (exists) {
        if (S_ISDIR(st.st_mode)) return fail(failure("replace", path, EISDIR));
        if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)) return write_directly(path, contents);
        if (!S_ISREG(st.st_mode))
            return fail("cannot write " + path + ": it is neither a regular file, a character device nor a FIFO");
        struct stat lst {};
        if (::lstat(path.c_str(), &lst) == 0 && S_ISLNK(lst.st_mode)) {
            char real[PATH_MAX];
            if (::realpath(path.c_str(), real) == nullptr) return fail(failure("resolve", path, errno));
            target = real;
        }
    }

    // O_EXCL | O_NOFOLLOW: never write through a stale or planted file of the same name.
    std::string tmp;
    int fd = -1;
    for (int attempt = 0; fd < 0 && attempt < 100; ++attempt) {
        // Appended piece by piece: `"." + std::to_string(n)` trips a GCC 12 -Wrestrict false positive.
        tmp = target;
        tmp += ".tmp.";
        tmp += std::to_string(::getpid());
        if (attempt) {
            tmp += '.';
            tmp += std::to_string(attempt);
        }
        fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
        if (fd < 0 && errno != EEXIST && errno != EINTR) return fail(failure("create", path, errno));
    }
    if (fd < 0) return fail(failure("create", path, EEXIST));
    // A replaced file keeps its permissions.
    if (exists) (void)::fchmod(fd, st.st_mode & 07777);
    int err = 0;
    const auto abandon = [&](const char* what) {
        if (fd >= 0) ::close(fd);
        ::unlink(tmp.c_str());
        return fail(failure(what, path, err));
    };
    if (!write_all(fd, contents, err)) return abandon("write");
    if (::fsync(fd) != 0) {
        err = errno;
        return abandon("write");
    }
    const int closing = fd;
    fd = -1;
    if (::close(closing) != 0) {
        err = errno;
        return abandon("write");
    }
    if (::rename(tmp.c_str(), target.c_str()) != 0) {
        err = errno;
        return abandon("replace");
    }
    // The rename itself reaches the disk only with its directory; a failure here loses nothing
    // that is not already in place, so it is not reported.
    const int dir = ::open(directory_of(target).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dir >= 0) {
        (void)::fsync(dir);
        ::close(dir);
    }
    return {};
}

}  // namespace qs
