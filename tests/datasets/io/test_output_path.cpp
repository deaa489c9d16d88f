// What --overwrite may replace (output_path.h) and how staged folders behave when processes die
// (staged_folder.h, file_lock.h). Every refusal is exercised on real folders in a temporary
// folder; the root and the repository are checked without any replacing code path.

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "reefmap/datasets/io/file_lock.h"
#include "reefmap/datasets/io/output_path.h"
#include "reefmap/datasets/io/staged_folder.h"
#include "support/expect_error.h"
#include "support/temp_dir.h"

namespace reefmap {
namespace {

namespace fs = std::filesystem;
using testing::ExpectInputError;
using testing::ReadTextFile;
using testing::TempDir;
using testing::WriteTextFile;

// A folder a previous reefmap command wrote (staged, with its marker).
void MakeOutput(const fs::path& folder, const std::string& content) {
  StagedFolder staged(folder, false);
  WriteTextFile(staged.path() / "map.ply", content);
  staged.Commit();
}

// Restores the working folder and $HOME a test changes.
class ScopedCwdAndHome {
 public:
  ScopedCwdAndHome(const fs::path& cwd, const fs::path& home) : cwd_(fs::current_path()) {
    const char* h = std::getenv("HOME");
    had_home_ = h != nullptr;
    if (had_home_) home_ = h;
    fs::current_path(cwd);
    ::setenv("HOME", home.c_str(), 1);
  }
  ~ScopedCwdAndHome() {
    fs::current_path(cwd_);
    if (had_home_) ::setenv("HOME", home_.c_str(), 1);
    else ::unsetenv("HOME");
  }

 private:
  fs::path cwd_;
  std::string home_;
  bool had_home_ = false;
};

TEST(OutputPath, OverwriteRefusesTheRootTheRepositoryHomeAndTheCurrentFolder) {
  TempDir dir;
  MakeOutput(dir / "work" / "in" / "out", "old");
  MakeOutput(dir / "home", "h");
  ScopedCwdAndHome scope(dir / "work" / "in", dir / "home");
  ExpectInputError([] { CheckReplaceableFolder("/"); }, {"file-system root"});
  ExpectInputError([] { CheckReplaceableFolder(REEFMAP_SOURCE_DIR); }, {"reefmap repository"});
  ExpectInputError([] { CheckReplaceableFolder(fs::path(REEFMAP_SOURCE_DIR) / "tests" / ".."); },
                   {"reefmap repository"});
  // Home and the current folder are reefmap outputs here, marker and all: still refused.
  ExpectInputError([&] { StagedFolder(dir / "home", true); }, {"is the home folder"});
  ExpectInputError([&] { StagedFolder(".", true); }, {"is the current folder"});
  ExpectInputError([&] { StagedFolder("out/..", true); }, {"is the current folder"});
  ExpectInputError([&] { StagedFolder("..", true); }, {"contains the current folder"});
  ExpectInputError([&] { StagedFolder(dir.path(), true); }, {"refusing to replace it: it contains the"});
  EXPECT_EQ(ReadTextFile(dir / "home" / "map.ply"), "h");
  EXPECT_EQ(ReadTextFile(dir / "work" / "in" / "out" / "map.ply"), "old");
  // Its own output below the current folder is replaceable.
  StagedFolder replace("out", true);
  WriteTextFile(replace.path() / "map.ply", "new");
  replace.Commit();
  EXPECT_EQ(ReadTextFile(dir / "work" / "in" / "out" / "map.ply"), "new");
}

TEST(OutputPath, OverwriteRefusesAnInputAndEveryFolderContainingIt) {
  TempDir dir;
  MakeOutput(dir / "data" / "seq", "sequence");
  WriteTextFile(dir / "data" / "spec.yaml", "scene: flat_seabed\n");
  ProtectInputPath(dir / "data" / "seq");
  ProtectInputPath(dir / "data" / "spec.yaml");
  fs::create_directories(dir / "data" / "sub");
  for (const fs::path& target : {dir / "data" / "seq", dir / "data", dir / "data" / ".",
                                 dir / "data" / "sub" / "..", dir / "data" / "seq" / ".."}) {
    ExpectInputError([&] { StagedFolder(target, true); }, {"an input of this command"});
  }
  // A symbolic link in the parent leads where the kernel goes: "link/.." is the link's parent.
  fs::create_directory_symlink(dir / "data" / "seq", dir / "link");
  ExpectInputError([&] { StagedFolder(dir / "link" / "..", true); }, {"an input of this command"});
  EXPECT_EQ(ReadTextFile(dir / "data" / "seq" / "map.ply"), "sequence");
  // An output file never lands on or inside an input.
  ExpectInputError([&] { CheckOutputFile(dir / "data" / "spec.yaml", true); }, {"is an input"});
  ExpectInputError([&] { CheckOutputFile(dir / "data" / "seq" / "x.png", true); }, {"inside"});
  ClearProtectedInputs();
  StagedFolder(dir / "data" / "seq", true);  // not an input any more: accepted
}

TEST(OutputPath, OverwriteRefusesAFileALinkAndAFolderOfSomeoneElsesFiles) {
  TempDir dir;
  WriteTextFile(dir / "notes.txt", "keep me");
  ExpectInputError([&] { StagedFolder(dir / "notes.txt", true); }, {"is a file"});
  WriteTextFile(dir / "thesis" / "chapter1.tex", "keep me too");
  ExpectInputError([&] { StagedFolder(dir / "thesis", true); }, {"did not write", kOutputMarkerFile});
  MakeOutput(dir / "out", "x");
  fs::create_directory_symlink(dir / "out", dir / "out_link");
  ExpectInputError([&] { StagedFolder(dir / "out_link", true); }, {"symbolic link"});
  EXPECT_EQ(ReadTextFile(dir / "notes.txt"), "keep me");
  EXPECT_EQ(ReadTextFile(dir / "thesis" / "chapter1.tex"), "keep me too");
  // An empty folder holds nothing to lose.
  fs::create_directory(dir / "empty");
  StagedFolder into_empty(dir / "empty", true);
  into_empty.Commit();
  EXPECT_TRUE(fs::is_regular_file(dir / "empty" / kOutputMarkerFile));
  // Without --overwrite nothing existing is replaced, whatever it is.
  ExpectInputError([&] { StagedFolder(dir / "out", false); }, {"already exists", "--overwrite"});
  // Output files: an existing one needs overwrite; a folder is never a file.
  ExpectInputError([&] { CheckOutputFile(dir / "notes.txt", false); }, {"already exists"});
  CheckOutputFile(dir / "notes.txt", true);
  ExpectInputError([&] { CheckOutputFile(dir / "thesis", true); }, {"is a folder"});
}

TEST(OutputPath, RunsFolderMustHoldRunsOrNothing) {
  TempDir dir;
  PrepareRunsFolder(dir / "runs");
  EXPECT_TRUE(fs::is_regular_file(dir / "runs" / kOutputMarkerFile));
  PrepareRunsFolder(dir / "runs");  // again: fine
  WriteTextFile(dir / "papers" / "draft.tex", "x");
  ExpectInputError([&] { PrepareRunsFolder(dir / "papers"); }, {"holds other files"});
  ExpectInputError([&] { PrepareRunsFolder(dir / "papers" / "draft.tex"); }, {"is a file"});
  // A runs folder of an older reefmap (no marker, but runs) is adopted.
  WriteTextFile(dir / "old" / "exp" / "d" / "m" / "1" / "run.json", "{}");
  PrepareRunsFolder(dir / "old");
  EXPECT_TRUE(fs::is_regular_file(dir / "old" / kOutputMarkerFile));
  EXPECT_FALSE(fs::exists(dir / "papers" / kOutputMarkerFile));
}

TEST(StagedFolder, OverwriteSwapsTheFoldersAtOnce) {
  TempDir dir;
  MakeOutput(dir / "out", "first");
  StagedFolder second(dir / "out", true);
  WriteTextFile(second.path() / "map.ply", "second");
  // Until the commit the old folder is complete and in place.
  EXPECT_EQ(ReadTextFile(dir / "out" / "map.ply"), "first");
  second.Commit();
  EXPECT_EQ(ReadTextFile(dir / "out" / "map.ply"), "second");
  std::size_t entries = 0;
  for (const auto& e : fs::directory_iterator(dir.path())) entries += e.path().filename() != "out";
  EXPECT_EQ(entries, 0u) << "the replaced folder and the staging folder are gone";
}

// A child process that stages a folder and dies without cleaning up (as under SIGKILL).
void StageAndDie(const fs::path& final_path, bool hold_until_killed) {
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    StagedFolder* staged = new StagedFolder(final_path, false);  // never destroyed
    WriteTextFile(staged->path() / "half.ply", "half");
    if (hold_until_killed) ::pause();
    ::_exit(0);
  }
  if (hold_until_killed) {
    // Let it get going, then kill it.
    for (int i = 0; i < 2000; ++i) {
      bool staged = false;
      for (const auto& e : fs::directory_iterator(final_path.parent_path())) {
        staged = staged || (IsStagingFolderName(e.path().filename().string()) &&
                            fs::exists(e.path() / "half.ply"));
      }
      if (staged) break;
      ::usleep(1000);
    }
    ::kill(pid, SIGKILL);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
}

std::size_t StagingFoldersIn(const fs::path& folder) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(folder)) n += IsStagingFolderName(e.path().filename().string());
  return n;
}

TEST(StagedFolder, StagingFoldersOfDeadProcessesAreRemovedAndLiveOnesKept) {
  TempDir dir;
  StageAndDie(dir / "out", true);
  StageAndDie(dir / "other", false);
  ASSERT_EQ(StagingFoldersIn(dir.path()), 2u);
  EXPECT_FALSE(fs::exists(dir / "out"));
  StagedFolder alive(dir / "third", false);  // held by this process
  ASSERT_EQ(StagingFoldersIn(dir.path()), 3u);
  // A new staged folder of "out" removes the dead one of "out" only.
  {
    StagedFolder again(dir / "out", false);
    EXPECT_EQ(StagingFoldersIn(dir.path()), 3u);  // dead "other", live "third", this one
  }
  EXPECT_EQ(StagingFoldersIn(dir.path()), 2u);
  // The sweep of a whole tree removes every dead one, and keeps the live one.
  EXPECT_EQ(RemoveStaleStagingFolders(dir.path(), true), 1u);
  EXPECT_EQ(StagingFoldersIn(dir.path()), 1u);
  EXPECT_TRUE(fs::exists(alive.path() / kOutputMarkerFile));
}

TEST(FileLock, ExcludesAnotherHolderAndDiesWithItsProcess) {
  TempDir dir;
  const fs::path file = dir / "run.lock";
  {
    FileLock held = FileLock::Acquire(file);
    EXPECT_FALSE(FileLock::TryAcquire(file).has_value()) << "a second open file is a second holder";
  }
  EXPECT_TRUE(FileLock::TryAcquire(file).has_value()) << "released with its object";
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    FileLock child = FileLock::Acquire(file);
    const char c = 'x';
    if (::write(ready[1], &c, 1) != 1) ::_exit(1);
    ::pause();
    ::_exit(0);
  }
  char c;
  ASSERT_EQ(::read(ready[0], &c, 1), 1);
  EXPECT_FALSE(FileLock::TryAcquire(file).has_value()) << "held by the child";
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  EXPECT_TRUE(FileLock::TryAcquire(file).has_value()) << "the kernel drops the lock of a killed process";
  ::close(ready[0]);
  ::close(ready[1]);
}

}  // namespace
}  // namespace reefmap
