#include "reefmap/datasets/io/file_lock.h"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "reefmap/core/status.h"

namespace reefmap {
namespace {

std::string Reason() { return std::strerror(errno); }

int OpenForLock(const std::filesystem::path& file, bool create) {
  const int flags = O_RDWR | O_CLOEXEC | (create ? O_CREAT : 0);
  int fd;
  do {
    fd = ::open(file.c_str(), flags, 0644);
  } while (fd < 0 && errno == EINTR);
  return fd;
}

// flock that retries when a signal interrupts the wait.
int Flock(int fd, int operation) {
  int r;
  do {
    r = ::flock(fd, operation);
  } while (r != 0 && errno == EINTR);
  return r;
}

}  // namespace

FileLock FileLock::Acquire(const std::filesystem::path& file) {
  const int fd = OpenForLock(file, true);
  if (fd < 0) throw InputError(file.string() + ": cannot open lock file: " + Reason());
  if (Flock(fd, LOCK_EX) != 0) {
    const std::string reason = Reason();
    ::close(fd);
    throw InputError(file.string() + ": cannot lock: " + reason);
  }
  return FileLock(fd, file);
}

std::optional<FileLock> FileLock::TryAcquire(const std::filesystem::path& file) {
  const int fd = OpenForLock(file, true);
  if (fd < 0) throw InputError(file.string() + ": cannot open lock file: " + Reason());
  if (Flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    ::close(fd);
    if (error == EWOULDBLOCK) return std::nullopt;
    throw InputError(file.string() + ": cannot lock: " + std::strerror(error));
  }
  return FileLock(fd, file);
}

std::optional<FileLock> FileLock::TryAcquireExisting(const std::filesystem::path& file) {
  const int fd = OpenForLock(file, false);
  if (fd < 0) return std::nullopt;
  if (Flock(fd, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd);
    return std::nullopt;
  }
  return FileLock(fd, file);
}

FileLock::FileLock(FileLock&& other) noexcept : fd_(other.fd_), path_(std::move(other.path_)) {
  other.fd_ = -1;
}

FileLock& FileLock::operator=(FileLock&& other) noexcept {
  if (this != &other) {
    Release();
    fd_ = other.fd_;
    path_ = std::move(other.path_);
    other.fd_ = -1;
  }
  return *this;
}

FileLock::~FileLock() { Release(); }

bool FileLock::StillAtPath() const {
  if (fd_ < 0) return false;
  struct stat held {}, at_path {};
  if (::fstat(fd_, &held) != 0 || ::stat(path_.c_str(), &at_path) != 0) return false;
  return held.st_dev == at_path.st_dev && held.st_ino == at_path.st_ino;
}

void FileLock::Release() {
  if (fd_ >= 0) {
    ::close(fd_);  // closing the last descriptor of the open file drops the lock
    fd_ = -1;
  }
}

}  // namespace reefmap
