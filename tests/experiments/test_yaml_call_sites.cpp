// Every reader of a YAML file goes through the strict loader (yaml_load.h): a missing file, a
// malformed one and one with a duplicate key give an InputError naming the file (and line), the
// same message the loader gives, whichever reader meets the file first.

#include <filesystem>
#include <functional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "reefmap/core/class_list.h"
#include "reefmap/datasets/io/sequence_metadata.h"
#include "reefmap/datasets/io/yaml_load.h"
#include "reefmap/datasets/noise/noise_presets.h"
#include "reefmap/experiments/command_line_config.h"
#include "reefmap/experiments/experiment_config.h"
#include "reefmap/experiments/figures.h"
#include "reefmap/experiments/generate/generator_spec.h"
#include "reefmap/experiments/mapper_registry.h"
#include "reefmap/experiments/run_store.h"
#include "reefmap/experiments/runner.h"
#include "reefmap/experiments/segmentation_files.h"
#include "reefmap/experiments/simulate/mission_config.h"
#include "support/expect_error.h"
#include "support/temp_dir.h"

namespace reefmap {
namespace {

namespace fs = std::filesystem;
using testing::ExpectInputError;
using testing::TempDir;
using testing::WriteTextFile;

// A reader of one YAML file: `file` is where the test puts the file below the folder, `read`
// reads it the way the program does (through the function that used to load it itself).
struct CallSite {
  std::string name;
  std::string file;
  std::function<void(const fs::path& dir)> read;
  std::vector<std::string> missing;  // what the message of a missing file names
};

// Test names and failure messages show the reader's name, not the bytes of the struct.
void PrintTo(const CallSite& site, std::ostream* os) { *os << site.name; }

// A complete run folder for the readers of runs (run.json marks it complete).
constexpr const char* kRunConfig = "runs/exp/room/surfel/1/config.resolved.yaml";

void MarkComplete(const fs::path& dir) {
  const fs::path run = (dir / kRunConfig).parent_path();
  WriteTextFile(run / "run.json", "{}\n");
}

std::vector<CallSite> CallSites() {
  const ClassList classes({{1, "floor"}, {2, "wall"}});
  return {
      {"ExperimentConfig", "exp.yaml",
       [](const fs::path& d) { LoadExperimentConfig(d / "exp.yaml", MapperNames()); }, {"exp.yaml"}},
      {"SceneSpec", "spec.yaml", [](const fs::path& d) { LoadGeneratorSpec(d / "spec.yaml", {}, {}); },
       {"spec.yaml", "not found"}},
      {"SegmentationNoisePreset", "noise.yaml",
       [](const fs::path& d) {
         WriteTextFile(d / "spec.yaml", "scene: indoor_room\nsegmentation_noise: {preset: noise.yaml}\n");
         LoadGeneratorSpec(d / "spec.yaml", {}, {});
       },
       {"spec.yaml:2", "noise.yaml"}},
      {"Mission", "mission.yaml", [](const fs::path& d) { LoadMissionConfig(d / "mission.yaml", {}); },
       {"mission.yaml", "not found"}},
      {"SegmentationClassMap", "class_map.yaml",
       [classes](const fs::path& d) { SegmentationClassMap::Load(d / "class_map.yaml", classes); },
       {"class_map.yaml", "not found"}},
      {"MapMethodBlock", "method.yaml", [](const fs::path& d) { ReadMethodBlock((d / "method.yaml").string(), {}); },
       {"method.yaml", "not found"}},
      {"EvaluateScoring", "evaluation.yaml",
       [](const fs::path& d) {
         ScoringArgs args;
         args.config = (d / "evaluation.yaml").string();
         ReadScoringRequest(args);
       },
       {"evaluation.yaml", "not found"}},
      {"RunConfig", kRunConfig,
       [](const fs::path& d) {
         MarkComplete(d);
         LoadRunConfig((d / kRunConfig).parent_path());
       },
       {"config.resolved.yaml", "not found"}},
      {"FigureRuns", kRunConfig,
       [](const fs::path& d) {
         MarkComplete(d);
         LoadRunRecords(d / "runs");
       },
       {"config.resolved.yaml", "not found"}},
      {"TableRuns", kRunConfig,
       [](const fs::path& d) {
         MarkComplete(d);
         CollectResultsTable({d / "runs"}, TableSpec{}, nullptr);
       },
       {"config.resolved.yaml", "not found"}},
      {"SequenceMetadata", "sequence.yaml", [](const fs::path& d) { ReadSequenceMetadata(d / "sequence.yaml"); },
       {"sequence.yaml"}},
      {"CameraPreset", "camera.yaml", [](const fs::path& d) { LoadCameraPreset((d / "camera.yaml").string()); },
       {"camera.yaml"}},
      {"DepthNoisePreset", "depth.yaml", [](const fs::path& d) { LoadDepthNoisePreset((d / "depth.yaml").string()); },
       {"depth.yaml"}},
  };
}

class YamlCallSite : public ::testing::TestWithParam<CallSite> {};

// The loader's own message for `text`, which every reader must pass on.
std::string LoaderMessage(const fs::path& file) {
  try {
    LoadYamlFileStrict(file);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << file << " loaded";
  return "";
}

TEST_P(YamlCallSite, MissingFileIsNamed) {
  TempDir dir;
  std::vector<std::string> fragments = GetParam().missing;
  try {
    GetParam().read(dir.path());
    ADD_FAILURE() << "a missing " << GetParam().file << " was read";
  } catch (const InputError& e) {
    for (const std::string& f : fragments) testing::ExpectContains(e.what(), f);
  }
}

TEST_P(YamlCallSite, MalformedYamlNamesFileLineAndColumn) {
  TempDir dir;
  const fs::path file = dir / GetParam().file;
  WriteTextFile(file, "a: 1\nb: [1, 2\n  c: {\n");
  const std::string expected = LoaderMessage(file);
  ASSERT_NE(expected.find(file.string() + ":"), std::string::npos) << expected;
  ASSERT_NE(expected.find("malformed YAML"), std::string::npos) << expected;
  ExpectInputError([&] { GetParam().read(dir.path()); }, {expected});
}

TEST_P(YamlCallSite, DuplicateKeyAndSecondDocumentNameTheirLine) {
  TempDir dir;
  const fs::path file = dir / GetParam().file;
  const std::pair<std::string, std::string> cases[] = {
      {"a: 1\nb: 2\na: 3\n", ":3: duplicate key 'a' (first on line 1)"},
      {"a: 1\n---\nb: 2\n", ":2: a second YAML document"},
  };
  for (const auto& [text, fragment] : cases) {
    WriteTextFile(file, text);
    ExpectInputError([&] { GetParam().read(dir.path()); }, {file.string() + fragment});
  }
}

INSTANTIATE_TEST_SUITE_P(EveryReader, YamlCallSite, ::testing::ValuesIn(CallSites()),
                         [](const ::testing::TestParamInfo<CallSite>& info) { return info.param.name; });

}  // namespace
}  // namespace reefmap
