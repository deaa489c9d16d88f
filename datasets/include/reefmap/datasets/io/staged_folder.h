#pragma once
// A folder written under a hidden staging name beside its final path and renamed into place by
// Commit(), so that an interrupted run never leaves a folder that looks complete. Destroying an
// uncommitted StagedFolder removes what was written.

#include <filesystem>

namespace reefmap {

class StagedFolder {
 public:
  // Creates "<parent>/.<name>.partial-<random>". Throws InputError when `final_path` exists and
  // `overwrite` is false.
  StagedFolder(const std::filesystem::path& final_path, bool overwrite);
  ~StagedFolder();
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;

  const std::filesystem::path& path() const { return staging_; }
  const std::filesystem::path& final_path() const { return final_; }
  bool committed() const { return committed_; }

  // Replaces an existing final folder when overwrite was allowed; throws otherwise.
  void Commit();

 private:
  std::filesystem::path final_, staging_;
  bool overwrite_;
  bool committed_ = false;
};

}  // namespace reefmap
