#pragma once
// A fresh temporary folder per test, removed when the object goes out of scope.

#include <filesystem>
#include <string>

namespace reefmap::testing {

class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

// Writes `text` to `path`, creating parent folders.
void WriteTextFile(const std::filesystem::path& path, const std::string& text);
std::string ReadTextFile(const std::filesystem::path& path);

// Runs the built `reefmap` CLI with `args`; returns its exit code and captures stdout+stderr.
int RunCli(const std::string& args, std::string* output);

}  // namespace reefmap::testing
