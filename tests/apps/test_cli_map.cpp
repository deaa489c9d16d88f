// `reefmap map` on label-free recordings (TUM RGB-D and ICL-NUIM have no labels and no classes):
// every mapper maps the geometry, says so once, and writes valid map files whose labels are the
// documented placeholder; options that need classes are refused before anything is written.

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <string>

#include "reefmap/core/class_list.h"
#include "reefmap/datasets/map_io/octomap_io.h"
#include "reefmap/datasets/map_io/pcd_io.h"
#include "reefmap/datasets/map_io/ply_io.h"
#include "reefmap/datasets/mesh_io/ply_mesh.h"
#include "reefmap/experiments/mapper_registry.h"
#include "support/expect_error.h"
#include "support/sequence_fixtures.h"
#include "support/label_free.h"
#include "support/temp_dir.h"

namespace reefmap {
namespace {

namespace fs = std::filesystem;
using testing::CountOccurrences;
using testing::ExpectContains;
using testing::LabelFreeSequences;
using testing::ReadTextFile;
using testing::RunCli;
using testing::TempDir;

constexpr const char* kNote = "note: the sequence has no classes: geometry only";

const LabelFreeSequences& Room() {
  static const TempDir dir;
  static const LabelFreeSequences sequences = testing::WriteLabelFreeSequences(dir.path(), 5);
  return sequences;
}

// Options that keep the small test maps dense (one surfel per 4 px, 10 cm cells).
std::string SmallMapOptions(const std::string& method) {
  if (method == "surfel") return " --set options.superpixels.grid_size_px=4";
  if (method == "octomap") return " --set options.resolution_m=0.1";
  if (method == "voxel" || method == "open3d_tsdf") {
    return " --set options.voxel_size_m=0.1 --set options.truncation_distance_m=0.3";
  }
  return "";
}

void ExpectUnknownLabels(const MapCloud& cloud, const fs::path& file) {
  ASSERT_FALSE(cloud.elements.empty()) << file;
  for (const MapElement& e : cloud.elements) {
    ASSERT_EQ(e.label, kUnknownClassId) << file;
    ASSERT_EQ(e.confidence, 0.0f) << file;
    ASSERT_EQ(e.entropy, 0.0f) << file;
    ASSERT_TRUE(e.p_W.allFinite()) << file;
  }
}

class CliMapLabelFree : public ::testing::TestWithParam<std::string> {};

TEST_P(CliMapLabelFree, TumFolderWithoutLabelsGivesAGeometryMapAndOneNote) {
  const std::string method = GetParam();
  TempDir dir;
  const fs::path out = dir / "map";
  std::string text;
  ASSERT_EQ(RunCli("map " + Room().tum.string() + " --method " + method + " --camera " +
                       Room().tum_camera.string() + SmallMapOptions(method) + " --out " +
                       out.string() + " --quiet",
                   &text),
            0)
      << text;
  EXPECT_EQ(CountOccurrences(text, kNote), 1u) << text;
  ExpectContains(text, "mapped     5 frames with " + method + " (0 bad, 0 rejected");
  const std::string log = ReadTextFile(out / "log.txt");
  EXPECT_EQ(CountOccurrences(log, kNote), 1u) << log;
  const YAML::Node resolved = YAML::LoadFile((out / "config.resolved.yaml").string());
  EXPECT_EQ(resolved["format"].as<std::string>(), "tum");
  EXPECT_TRUE(resolved["semantics"].IsMap() && resolved["semantics"].size() == 0)
      << "semantic options of a label-free map are unused: " << resolved["semantics"];

  const MapCloud ply = ReadCloudPly(out / "map.ply");
  ExpectUnknownLabels(ply, out / "map.ply");
  const MapCloud pcd = ReadCloudPcd(out / "map.pcd");
  ExpectUnknownLabels(pcd, out / "map.pcd");
  EXPECT_EQ(pcd.elements.size(), ply.elements.size());
  if (method == "octomap") {
    const auto tree = ReadOctoMap(out / "map.ot");
    ASSERT_NE(tree, nullptr);
    EXPECT_GT(tree->size(), 0u);
    ExpectUnknownLabels(ReadCloudPly(out / "map_labels.ply"), out / "map_labels.ply");
  } else {
    // Surfel discs or marching cubes: a valid mesh whose vertex labels are unknown too.
    ASSERT_TRUE(fs::exists(out / "map_mesh.ply")) << method << " wrote no mesh";
    EXPECT_GT(ReadPlyMesh(out / "map_mesh.ply").mesh.triangles.size(), 0u);
    for (const MapElement& v : ReadCloudPly(out / "map_mesh.ply").elements) {
      ASSERT_EQ(v.label, kUnknownClassId);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(EveryMapper, CliMapLabelFree, ::testing::ValuesIn(MapperNames()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           return info.param;
                         });

TEST(CliMap, IclNuimFolderWithoutLabelsIsMappedGeometryOnly) {
  TempDir dir;
  testing::WriteIclTumFixture(dir / "icl", 2, 640, 480);
  std::string text;
  ASSERT_EQ(RunCli("map --format icl " + (dir / "icl").string() +
                       " --method voxel --set options.voxel_size_m=0.1 --out " +
                       (dir / "map").string() + " --quiet",
                   &text),
            0)
      << text;
  EXPECT_EQ(CountOccurrences(text, kNote), 1u) << text;
  ExpectUnknownLabels(ReadCloudPly(dir / "map" / "map.ply"), dir / "map" / "map.ply");
}

TEST(CliMap, LabelFreeSequenceRefusesWhatNeedsClassesAndWritesNothing) {
  TempDir dir;
  const std::string base = "map " + Room().tum.string() + " --camera " +
                           Room().tum_camera.string() + " --method voxel --quiet --out ";
  struct Case {
    std::string args, fragment;
  };
  const Case cases[] = {
      {" --colour-by label", "--colour-by label needs classes, but the sequence has no classes"},
      {" --colour-by entropy", "--colour-by entropy needs classes"},
      {" --per-class", "--per-class needs classes"},
      {" --set segmentation.source=colour_threshold",
       "segmentation.source: colour_threshold gives labels, but the sequence has no classes"},
      {" --set segmentation.source=ground_truth", "ground_truth gives labels"},
      {" --set semantics.no_such_key=1", "semantics.no_such_key"},
  };
  int n = 0;
  for (const Case& c : cases) {
    const fs::path out = dir / ("out" + std::to_string(n++));
    std::string text;
    EXPECT_EQ(RunCli(base + out.string() + c.args, &text), 1) << c.args << "\n" << text;
    ExpectContains(text, c.fragment);
    EXPECT_FALSE(fs::exists(out)) << c.args << ": an output folder was left behind";
  }
  // Fusion options are read but unused: a label-free map ignores them rather than failing.
  std::string text;
  EXPECT_EQ(
      RunCli(base + (dir / "ok").string() +
                 " --set semantics.model=multiclass_logodds --set semantics.class_of_interest=x",
             &text),
      0)
      << text;
  EXPECT_EQ(CountOccurrences(text, kNote), 1u) << text;
}

}  // namespace
}  // namespace reefmap
