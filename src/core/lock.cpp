#include "core/lock.h"

#include "core/error.h"
#include "core/log.h"

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <fcntl.h>
#include <sys/file.h>
#include <thread>
#include <unistd.h>

namespace meridian {

namespace fs = std::filesystem;

fs::path WriterLock::lockPath(const fs::path& target) {
    fs::path p = target;
    p += ".lock";
    return p;
}

namespace {

// The pid the holder wrote into the lock file (0 if none yet).
long holderPid(int fd) {
    char buf[32] = {};
    const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
    if (n <= 0) return 0;
    return std::strtol(buf, nullptr, 10);
}

} // namespace

WriterLock::WriterLock(const fs::path& target, double waitSeconds) {
    const fs::path path = lockPath(target);
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) fail("{}: cannot create the lock file: {}", path.string(), std::strerror(errno));
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::duration<double>(waitSeconds);
    bool told = false;
    while (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
        if (errno != EWOULDBLOCK && errno != EINTR) {
            const int err = errno;
            ::close(fd_);
            fail("{}: cannot lock: {}", path.string(), std::strerror(err));
        }
        const long pid = holderPid(fd_);
        if (std::chrono::steady_clock::now() >= deadline) {
            ::close(fd_);
            fail("{} is being written by pid {}", target.string(), pid);
        }
        if (!told) {
            logInfo("{} is being written by pid {}; waiting for it (up to {} s)", target.string(),
                    pid, waitSeconds);
            told = true;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    // Ours: record who holds it, for the message another writer gets.
    const std::string pid = std::to_string(::getpid()) + "\n";
    if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) != ssize_t(pid.size()))
        logWarn("{}: cannot record the writer's pid: {}", path.string(), std::strerror(errno));
}

WriterLock::~WriterLock() {
    // The lock file stays: removing it would let a third writer lock a new file while a second
    // still waits on the old one.
    if (fd_ >= 0) ::close(fd_);
}

size_t removeStaleTemporaries(const fs::path& target) {
    const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
    const std::string prefix = target.filename().string() + ".tmp.";
    size_t removed = 0;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
        const std::string name = entry.path().filename().string();
        if (!name.starts_with(prefix)) continue;
        const std::string digits = name.substr(prefix.size());
        if (digits.empty() || digits.size() > 10 ||
            digits.find_first_not_of("0123456789") != std::string::npos)
            continue;
        const long pid = std::strtol(digits.c_str(), nullptr, 10);
        // A live process (another program's, after pid reuse, or a writer that does not lock)
        // keeps its file; EPERM means the process exists.
        if (pid == long(::getpid()) || ::kill(pid_t(pid), 0) == 0 || errno != ESRCH) continue;
        std::error_code rmEc;
        if (fs::remove(entry.path(), rmEc)) {
            logInfo("{}: removed the temporary file of a writer that died (pid {})",
                    entry.path().string(), pid);
            ++removed;
        }
    }
    return removed;
}

} // namespace meridian
