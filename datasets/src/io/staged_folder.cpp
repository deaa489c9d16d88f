#include "reefmap/datasets/io/staged_folder.h"

#include <random>
#include <sstream>

#include "reefmap/core/status.h"

namespace reefmap {
namespace fs = std::filesystem;

StagedFolder::StagedFolder(const fs::path& final_path, bool overwrite)
    : final_(fs::absolute(final_path).lexically_normal()), overwrite_(overwrite) {
  if (final_.filename().empty()) final_ = final_.parent_path();
  if (fs::exists(final_) && !overwrite_) {
    throw InputError(final_.string() + ": already exists (choose another folder or overwrite)");
  }
  std::random_device rd;
  std::ostringstream name;
  name << "." << final_.filename().string() << ".partial-" << std::hex << rd() << rd();
  staging_ = final_.parent_path() / name.str();
  fs::create_directories(staging_);
}

StagedFolder::~StagedFolder() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(staging_, ec);
  }
}

void StagedFolder::Commit() {
  if (committed_) throw InputError(final_.string() + ": already committed");
  if (fs::exists(final_)) {
    if (!overwrite_) throw InputError(final_.string() + ": already exists");
    fs::remove_all(final_);
  }
  fs::rename(staging_, final_);
  committed_ = true;
}

}  // namespace reefmap
