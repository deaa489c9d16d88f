// `reefmap generate` and `reefmap preview`: outputs, summaries and exit codes.

#include <gtest/gtest.h>

#include "reefmap/datasets/io/image_io.h"
#include "support/expect_error.h"
#include "support/temp_dir.h"

namespace reefmap {
namespace {

namespace fs = std::filesystem;
using testing::ExpectContains;
using testing::RunCli;
using testing::TempDir;
using testing::WriteTextFile;

const char* kSpec = R"(scene: indoor_room
scene_options: {size_x_m: 4.0, size_y_m: 4.0, blue_objects: 2, other_objects: 1}
camera: {fx: 40, fy: 40, cx: 31.5, cy: 23.5, width: 64, height: 48}
trajectory: {type: orbit, frames: 3, radius_m: 1.2, height_above_m: 1.0}
segmentation_noise: {blobs_per_frame: 1}
)";

TEST(CliGenerate, WritesASequenceThatInfoAndPreviewRead) {
  TempDir dir;
  WriteTextFile(dir / "room.yaml", kSpec);
  const std::string seq = (dir / "seq").string();
  std::string out;
  ASSERT_EQ(RunCli("generate " + (dir / "room.yaml").string() + " --out " + seq +
                       " --seed 4 --set trajectory.frames=5",
                   &out),
            0)
      << out;
  ExpectContains(out, "sequence     " + seq);
  ExpectContains(out, "indoor_room, seed 4");
  ExpectContains(out, "frames       5 at 64x48");
  ExpectContains(out, "ms per frame");
  ExpectContains(out, "5/5");  // the progress bar's last step

  ASSERT_EQ(RunCli("info " + seq, &out), 0) << out;
  ExpectContains(out, "5 associated (5 good, 0 bad)");
  ExpectContains(out, "blue_object");
  ExpectContains(out, "provenance   seed: 4");

  const fs::path png = dir / "sheet.png";
  ASSERT_EQ(RunCli("preview " + seq + " --frame 2 --out " + png.string(), &out), 0) << out;
  const cv::Mat sheet = ReadRgbImage(png);
  EXPECT_EQ(sheet.cols, 4 * 64);
  EXPECT_GT(sheet.rows, 48);

  // An existing folder needs --overwrite.
  EXPECT_EQ(RunCli("generate " + (dir / "room.yaml").string() + " --out " + seq + " --quiet", &out), 1);
  ExpectContains(out, "exists");
  EXPECT_EQ(RunCli("generate " + (dir / "room.yaml").string() + " --out " + seq + " --quiet --overwrite", &out), 0)
      << out;
}

TEST(CliGenerate, BadInputExitsOneWithoutAnOutputFolder) {
  TempDir dir;
  const std::string seq = (dir / "seq").string();
  std::string out;
  WriteTextFile(dir / "bad_scene.yaml", "scene: atlantis\n");
  EXPECT_EQ(RunCli("generate " + (dir / "bad_scene.yaml").string() + " --out " + seq, &out), 1);
  ExpectContains(out, "error: ");
  ExpectContains(out, "unknown scene 'atlantis'");

  WriteTextFile(dir / "bad_camera.yaml", "scene: flat_seabed\ncamera: {width: -4}\n");
  EXPECT_EQ(RunCli("generate " + (dir / "bad_camera.yaml").string() + " --out " + seq, &out), 1);
  ExpectContains(out, "bad_camera.yaml:2");
  ExpectContains(out, "width and height must be positive");

  WriteTextFile(dir / "poses.txt", "0.0 0 0 3 1 0 0 0\n0.1 0 0 3 1 0 0\n");
  WriteTextFile(dir / "bad_traj.yaml", "scene: flat_seabed\ntrajectory: {type: tum_file, file: poses.txt}\n");
  EXPECT_EQ(RunCli("generate " + (dir / "bad_traj.yaml").string() + " --out " + seq, &out), 1);
  ExpectContains(out, "poses.txt");

  WriteTextFile(dir / "mesh.yaml", "scene: mesh_file\nscene_options: {path: missing.obj}\n");
  EXPECT_EQ(RunCli("generate " + (dir / "mesh.yaml").string() + " --out " + seq, &out), 1);
  ExpectContains(out, "missing.obj");

  WriteTextFile(dir / "room.yaml", kSpec);
  EXPECT_EQ(RunCli("generate " + (dir / "room.yaml").string() + " --out " + seq + " --set frames", &out), 1);
  ExpectContains(out, "key=value");
  EXPECT_EQ(RunCli("generate " + (dir / "room.yaml").string() + " --out " + seq +
                       " --set trajectory.radius=2",
                   &out),
            1);
  ExpectContains(out, "unknown key 'trajectory.radius'");
  EXPECT_FALSE(fs::exists(seq));
}

TEST(CliGenerate, UsageErrorsAndPreviewErrors) {
  TempDir dir;
  std::string out;
  EXPECT_EQ(RunCli("generate", &out), 2) << out;
  EXPECT_EQ(RunCli("generate spec.yaml", &out), 2) << out;  // --out is required
  EXPECT_EQ(RunCli("preview " + dir.path().string(), &out), 2) << out;  // --out is required
  EXPECT_EQ(RunCli("generate --help", &out), 0);
  ExpectContains(out, "--set");

  WriteTextFile(dir / "room.yaml", kSpec);
  const std::string seq = (dir / "seq").string();
  ASSERT_EQ(RunCli("generate " + (dir / "room.yaml").string() + " --out " + seq + " --quiet", &out), 0) << out;
  EXPECT_EQ(RunCli("preview " + seq + " --frame 3 --out " + (dir / "x.png").string(), &out), 1);
  ExpectContains(out, "--frame 3 is out of range");
  ExpectContains(out, "has 3 frames");
  EXPECT_EQ(RunCli("preview " + (dir / "nothing").string() + " --out " + (dir / "x.png").string(), &out), 1);
  EXPECT_FALSE(fs::exists(dir / "x.png"));
}

}  // namespace
}  // namespace reefmap
