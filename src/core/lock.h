// One writer at a time (docs/baker.md "One writer at a time"): an advisory flock(2) on a lock
// file beside the file being written, PATH.lock, which holds the writer's process id for the
// message another writer gets. The lock is released when the holder exits, however it exits
// (kill -9 included): the kernel drops flock locks with the last descriptor.
#pragma once

#include <filesystem>
#include <string>

namespace meridian {

class WriterLock {
  public:
    // Locks `target` for writing. When another process holds the lock: waits up to
    // `waitSeconds` (0: not at all), saying once that it waits, then throws Error
    // "TARGET is being written by pid N".
    WriterLock(const std::filesystem::path& target, double waitSeconds);
    ~WriterLock();
    WriterLock(const WriterLock&) = delete;
    WriterLock& operator=(const WriterLock&) = delete;

    static std::filesystem::path lockPath(const std::filesystem::path& target);

  private:
    int fd_ = -1;
};

// Removes the temporary files writeFileAtomic left beside `target` (TARGET.tmp.PID) whose
// writer process no longer exists, i.e. writers killed between the write and the rename.
// Call it holding the target's WriterLock. Returns how many were removed.
size_t removeStaleTemporaries(const std::filesystem::path& target);

} // namespace meridian
