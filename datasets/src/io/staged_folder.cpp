#include "reefmap/datasets/io/staged_folder.h"

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <random>
#include <sstream>

#include "reefmap/core/status.h"
#include "reefmap/datasets/io/output_path.h"

namespace reefmap {
namespace fs = std::filesystem;

namespace {

constexpr const char* kPartialTag = ".partial-";
constexpr const char* kReplacedTag = ".replaced-";

std::string RandomSuffix() {
  std::random_device rd;
  std::ostringstream s;
  s << std::hex << rd() << rd();
  return s.str();
}

fs::path Sibling(const fs::path& final_path, const char* tag) {
  return final_path.parent_path() / ("." + final_path.filename().string() + tag + RandomSuffix());
}

void CheckTarget(const fs::path& final_path, bool overwrite) {
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(final_path, ec))) return;
  if (!overwrite) {
    throw InputError(final_path.string() +
                     ": already exists (choose another folder, or pass --overwrite to replace it)");
  }
  CheckReplaceableFolder(final_path);
}

// Whether nothing holds the staging folder: its marker is unlocked (the owner died), or it has
// no marker and is older than ten minutes.
bool IsStale(const fs::path& folder) {
  const fs::path marker = folder / kOutputMarkerFile;
  std::error_code ec;
  if (fs::exists(marker, ec)) {
    std::optional<FileLock> lock = FileLock::TryAcquireExisting(marker);
    return lock && lock->StillAtPath();
  }
  const auto written = fs::last_write_time(folder, ec);
  if (ec) return false;
  return fs::file_time_type::clock::now() - written > std::chrono::minutes(10);
}

}  // namespace

bool IsStagingFolderName(const std::string& name) {
  return !name.empty() && name[0] == '.' &&
         (name.find(kPartialTag) != std::string::npos || name.find(kReplacedTag) != std::string::npos);
}

std::size_t RemoveStaleStagingFolders(const fs::path& root, bool recursive,
                                      const std::string& final_name) {
  std::size_t removed = 0;
  std::error_code ec;
  if (!fs::is_directory(root, ec)) return 0;
  const std::string partial_prefix = "." + final_name + kPartialTag;
  const std::string replaced_prefix = "." + final_name + kReplacedTag;
  auto matches = [&](const std::string& name) {
    if (!IsStagingFolderName(name)) return false;
    if (final_name.empty()) return true;
    return name.rfind(partial_prefix, 0) == 0 || name.rfind(replaced_prefix, 0) == 0;
  };
  std::vector<fs::path> stale;
  if (recursive) {
    for (auto it = fs::recursive_directory_iterator(root, fs::directory_options::skip_permission_denied, ec);
         !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
      if (!it->is_directory(ec)) continue;
      const std::string name = it->path().filename().string();
      if (!IsStagingFolderName(name)) {
        // A committed output (a run, a cached sequence) is complete: nothing is staged inside.
        if (fs::is_regular_file(it->path() / kOutputMarkerFile, ec)) it.disable_recursion_pending();
        continue;
      }
      it.disable_recursion_pending();
      if (IsStale(it->path())) stale.push_back(it->path());
    }
  } else {
    for (auto it = fs::directory_iterator(root, ec); !ec && it != fs::directory_iterator();
         it.increment(ec)) {
      const std::string name = it->path().filename().string();
      if (it->is_directory(ec) && matches(name) && IsStale(it->path())) stale.push_back(it->path());
    }
  }
  for (const fs::path& p : stale) {
    std::error_code remove_ec;
    fs::remove_all(p, remove_ec);
    if (!remove_ec) ++removed;
  }
  return removed;
}

StagedFolder::StagedFolder(const fs::path& final_path, bool overwrite)
    : final_(ResolveOutputPath(final_path)), overwrite_(overwrite) {
  CheckTarget(final_, overwrite_);
  std::error_code ec;
  fs::create_directories(final_.parent_path(), ec);
  if (ec) {
    throw InputError(final_.string() + ": cannot create its parent folder " +
                     final_.parent_path().string() + ": " + ec.message());
  }
  RemoveStaleStagingFolders(final_.parent_path(), false, final_.filename().string());
  staging_ = Sibling(final_, kPartialTag);
  if (!fs::create_directory(staging_, ec) || ec) {
    throw InputError(staging_.string() + ": cannot create the staging folder: " +
                     (ec ? ec.message() : std::string("it exists")));
  }
  try {
    // Lock the marker as it is created, then write it: a marker nobody holds means a dead
    // process (IsStale), so it must never sit unlocked while this one writes it.
    std::optional<FileLock> lock = FileLock::TryAcquire(staging_ / kOutputMarkerFile);
    if (!lock) throw InputError(staging_.string() + ": staging folder locked by another process");
    lock_ = std::move(*lock);
    WriteOutputMarker(staging_);
  } catch (...) {
    fs::remove_all(staging_, ec);
    throw;
  }
}

StagedFolder::~StagedFolder() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(staging_, ec);
  }
  lock_.Release();
}

void StagedFolder::Commit() {
  if (committed_) throw InputError(final_.string() + ": already committed");
  std::error_code ec;
  if (fs::exists(fs::symlink_status(final_, ec))) {
    CheckTarget(final_, overwrite_);
    // Swap the two folders in one step; the old one then sits at the staging path.
    if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, final_.c_str(), RENAME_EXCHANGE) == 0) {
      fs::remove_all(staging_, ec);
    } else if (errno == EINVAL || errno == ENOSYS || errno == EOPNOTSUPP) {
      const fs::path aside = Sibling(final_, kReplacedTag);
      fs::rename(final_, aside, ec);
      if (ec) throw InputError(final_.string() + ": cannot move it aside to replace it: " + ec.message());
      fs::rename(staging_, final_, ec);
      if (ec) {
        std::error_code back;
        fs::rename(aside, final_, back);
        throw InputError(final_.string() + ": cannot replace it: " + ec.message());
      }
      fs::remove_all(aside, ec);
    } else {
      throw InputError(final_.string() + ": cannot replace it: " + std::strerror(errno));
    }
  } else if (::rename(staging_.c_str(), final_.c_str()) != 0) {
    if (errno == EEXIST || errno == ENOTEMPTY) {
      throw InputError(final_.string() +
                       ": already exists (another process wrote it while this one was running)");
    }
    throw InputError(final_.string() + ": cannot move the finished folder into place: " +
                     std::strerror(errno));
  }
  committed_ = true;
  lock_.Release();
}

}  // namespace reefmap
