// Replays every file of the fuzzing seed corpora (tests/fuzz/corpus/<target>/) and of the
// regression folders (tests/fuzz/regressions/<target>/: one input per finding of the fuzzers,
// kept after its fix) through the fuzz targets, in every build: a regression is a crash, a
// sanitizer report or an exception other than InputError here. Seeds named ok_* are valid
// inputs and must be accepted, so that the corpora keep covering the parsers' success paths.

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fuzz/fuzz_targets.h"

namespace reefmap {
namespace {

namespace fs = std::filesystem;
using fuzz::FuzzTarget;

const fs::path kFuzzDir = fs::path(REEFMAP_SOURCE_DIR) / "tests" / "fuzz";

std::vector<fs::path> FilesIn(const fs::path& folder) {
  std::vector<fs::path> files;
  if (!fs::is_directory(folder)) return files;
  for (const auto& e : fs::directory_iterator(folder)) {
    if (e.is_regular_file()) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string Bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

class FuzzCorpus : public ::testing::TestWithParam<FuzzTarget> {
 protected:
  static void SetUpTestSuite() { fuzz::ConfigureForFuzzing(); }
};

TEST_P(FuzzCorpus, SeedsAndRegressionsRunCleanlyAndValidSeedsAreAccepted) {
  const FuzzTarget& target = GetParam();
  const std::vector<fs::path> seeds = FilesIn(kFuzzDir / "corpus" / target.name);
  ASSERT_GE(seeds.size(), 2u) << "every target needs a seed corpus in tests/fuzz/corpus/" << target.name;
  std::size_t valid = 0;
  for (const fs::path& file : seeds) {
    const std::string bytes = Bytes(file);
    const bool accepted = target.run(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    if (file.filename().string().rfind("ok_", 0) == 0) {
      ++valid;
      EXPECT_TRUE(accepted) << file << " is a valid input and must be accepted";
    }
  }
  EXPECT_GE(valid, 1u) << "tests/fuzz/corpus/" << target.name << " needs a valid seed (ok_*)";
  for (const fs::path& file : FilesIn(kFuzzDir / "regressions" / target.name)) {
    SCOPED_TRACE(file.string());
    const std::string bytes = Bytes(file);
    target.run(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  }
}

INSTANTIATE_TEST_SUITE_P(Parsers, FuzzCorpus, ::testing::ValuesIn(fuzz::FuzzTargets()),
                         [](const ::testing::TestParamInfo<FuzzTarget>& info) {
                           return std::string(info.param.name);
                         });

}  // namespace
}  // namespace reefmap
