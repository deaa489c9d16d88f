// `reefmap table --missions`: one row per simulate output folder, navigation columns only where
// a mission reports them, errors for folders that are not mission outputs.

#include <gtest/gtest.h>

#include "reefmap/experiments/mission_table.h"
#include "support/expect_error.h"
#include "support/temp_dir.h"

namespace reefmap {
namespace {

using testing::TempDir;
using testing::WriteTextFile;

TEST(MissionTable, OneRowPerMissionWithItsMetrics) {
  TempDir dir;
  std::filesystem::create_directories(dir / "diver_flat");
  std::filesystem::create_directories(dir / "diver_flat_as_published");
  WriteTextFile(dir / "diver_flat" / "metrics.json",
                R"({"mission": "diver_following", "metrics": {"altitude_rmse_m": 0.014,
                    "tracker_rmse_m": 0.18, "following_distance_rmse_m": 0.5,
                    "diver_in_view_fraction": 1.0}, "timing": {"steps": 2400}})");
  WriteTextFile(dir / "diver_flat_as_published" / "metrics.json",
                R"({"mission": "diver_following", "metrics": {"altitude_rmse_m": 0.015,
                    "tracker_rmse_m": 15.5, "following_distance_rmse_m": 15.4,
                    "diver_in_view_fraction": 0.39}})");
  const ResultsTable t = CollectMissionTable({dir / "diver_flat", dir / "diver_flat_as_published/"});
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[1].keys, std::vector<std::string>{"diver_flat_as_published"});
  ASSERT_EQ(t.columns.size(), 4u);  // no terrain-following columns
  EXPECT_EQ(t.columns[1].name, "tracker RMSE");
  EXPECT_EQ(t.rows[1].values[1], std::vector<double>{15.5});
  EXPECT_EQ(t.rows[1].values[3], std::vector<double>{39.0});  // fraction → %
  const std::string md = RenderTable(t, TableFormat::kMarkdown);
  EXPECT_NE(md.find("| diver_flat | **0.014** | **0.18** | **0.50** | **100** |"), std::string::npos) << md;
}

TEST(MissionTable, FoldersThatAreNotMissionOutputsAreErrors) {
  TempDir dir;
  testing::ExpectInputError([&] { CollectMissionTable({dir / "none"}); }, {"none", "metrics.json", "not found"});
  std::filesystem::create_directories(dir / "run");
  WriteTextFile(dir / "run" / "metrics.json", R"({"geometry": {"accuracy_m": {"mean": 0.01}}})");
  testing::ExpectInputError([&] { CollectMissionTable({dir / "run"}); }, {"run", "no mission metrics"});
  WriteTextFile(dir / "run" / "metrics.json", "{ broken");
  testing::ExpectInputError([&] { CollectMissionTable({dir / "run"}); }, {"metrics.json"});
}

}  // namespace
}  // namespace reefmap
