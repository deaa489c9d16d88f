#pragma once
// Advisory whole-file locks (flock(2)) for cooperation between reefmap processes on one folder:
// two shards of a Slurm array, two `reefmap run` on one runs folder. The kernel drops a lock
// when its process dies, even by SIGKILL, so a lock never outlives its holder and nothing has
// to be cleaned up after a crash. Locks are per open file: two FileLocks on one file exclude
// each other inside one process too.
//
// On NFS, Linux maps flock onto POSIX byte-range locks (lockd), so the locks hold across the
// nodes of a cluster that share the folder.

#include <filesystem>
#include <optional>

namespace reefmap {

class FileLock {
 public:
  // Opens (creating it if needed) `file` and waits until the exclusive lock is held.
  // Throws InputError naming the file when it cannot be opened or locked.
  static FileLock Acquire(const std::filesystem::path& file);
  // As Acquire, but returns nullopt at once when another holder has the lock.
  static std::optional<FileLock> TryAcquire(const std::filesystem::path& file);
  // Locks a file that must already exist (never creates it); nullopt when it is missing or held.
  static std::optional<FileLock> TryAcquireExisting(const std::filesystem::path& file);

  FileLock() = default;  // holds nothing
  FileLock(FileLock&& other) noexcept;
  FileLock& operator=(FileLock&& other) noexcept;
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;
  ~FileLock();

  const std::filesystem::path& path() const { return path_; }
  bool held() const { return fd_ >= 0; }
  // Whether the locked open file is still the one at path() (it was not deleted or replaced).
  bool StillAtPath() const;
  void Release();

 private:
  FileLock(int fd, std::filesystem::path path) : fd_(fd), path_(std::move(path)) {}
  int fd_ = -1;
  std::filesystem::path path_;
};

}  // namespace reefmap
