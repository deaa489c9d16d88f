#pragma once
// A folder written under a hidden staging name beside its final path and renamed into place by
// Commit(), so that an interrupted run never leaves a folder that looks complete. Destroying an
// uncommitted StagedFolder removes what was written.
//
// The staging folder "<parent>/.<name>.partial-<random>" starts with reefmap's marker file
// (output_path.h), on which the StagedFolder holds a lock (file_lock.h) until it is committed
// or destroyed. A staging folder whose marker nobody holds belongs to a process that died (even
// by SIGKILL): RemoveStaleStagingFolders deletes those, and every new StagedFolder does it for
// the staging folders of its own final path.
//
// Replacing an existing folder (overwrite) is allowed only where CheckReplaceableFolder accepts
// it, and happens as one atomic exchange of the two folders (renameat2 RENAME_EXCHANGE; a
// rename aside and back where the file system lacks it), so readers never see a missing or
// half-replaced folder, and two writers of one path never corrupt each other.

#include <filesystem>

#include "reefmap/datasets/io/file_lock.h"

namespace reefmap {

class StagedFolder {
 public:
  // Creates "<parent>/.<name>.partial-<random>". Throws InputError when `final_path` exists
  // and `overwrite` is false, or when overwrite may not replace it (CheckReplaceableFolder).
  StagedFolder(const std::filesystem::path& final_path, bool overwrite);
  ~StagedFolder();
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;

  const std::filesystem::path& path() const { return staging_; }
  const std::filesystem::path& final_path() const { return final_; }
  bool committed() const { return committed_; }

  // Moves the staging folder to the final path, replacing an existing folder there when
  // overwrite was allowed (and CheckReplaceableFolder still accepts it); throws otherwise.
  void Commit();

 private:
  std::filesystem::path final_, staging_;
  bool overwrite_;
  bool committed_ = false;
  FileLock lock_;  // on the staging folder's marker file, held until Commit or destruction
};

// Whether `name` is the name of a staging folder (".<name>.partial-…" or ".<name>.replaced-…").
bool IsStagingFolderName(const std::string& name);

// Deletes the staging folders of dead processes: below `root` (recursively, not descending into
// staging folders or committed outputs) when `recursive`, else only the direct children of `root` that stage
// `final_name` (every staging child when `final_name` is empty). Staging folders whose marker
// is locked by a live process are kept, as are ones without a marker younger than ten minutes
// (a process that has just created it). Returns the number removed; never throws.
std::size_t RemoveStaleStagingFolders(const std::filesystem::path& root, bool recursive,
                                      const std::string& final_name = "");

}  // namespace reefmap
