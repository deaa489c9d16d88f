// Segmentation errors on generated sequences, measured on the shipped specs: the colour
// threshold errs on the lit, noisy room with distractors (and is exact on a matte, noiseless
// render), and the cnn_like label-noise preset lands in its per-frame mIoU band on the
// comparison's room and reef.

#include <map>

#include <gtest/gtest.h>

#include "reefmap/core/semantics/colour_threshold.h"
#include "reefmap/datasets/sequence_reader.h"
#include "reefmap/experiments/generate/generate_sequence.h"
#include "support/temp_dir.h"

namespace reefmap {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;

fs::path ShippedSpec(const std::string& name) {
  return fs::path(REEFMAP_SOURCE_DIR) / "experiments" / "configs" / "scenes" / name;
}

fs::path Generate(const TempDir& dir, const std::string& spec, const YAML::Node& overrides) {
  const fs::path out = dir / "sequence";
  GenerateOptions options;
  options.overwrite = true;
  GenerateSequence(LoadGeneratorSpec(ShippedSpec(spec), overrides), out, options);
  return out;
}

// Blue IoU of the default colour threshold over every frame, counted pixel by pixel.
double ColourThresholdBlueIoU(const fs::path& sequence) {
  auto reader = OpenSequence(sequence);
  const ClassList& classes = reader->info().classes;
  const std::uint16_t blue = classes[*classes.IndexOfName("blue_object")].id;
  ColourThresholdOptions threshold;
  threshold.object_class_id = blue;
  threshold.background_class_id = classes[*classes.IndexOfName("floor")].id;
  double tp = 0, fp = 0, fn = 0;
  for (ReadResult r = reader->Next(); r.kind != ReadResult::Kind::kEnd; r = reader->Next()) {
    EXPECT_EQ(r.kind, ReadResult::Kind::kFrame) << r.reason;
    cv::Mat labels;
    EXPECT_TRUE(SegmentByColourThreshold(r.frame.rgb, threshold, r.index, &labels).ok());
    for (int v = 0; v < labels.rows; ++v) {
      for (int u = 0; u < labels.cols; ++u) {
        const std::uint16_t truth = r.frame.gt_labels.at<std::uint16_t>(v, u);
        if (truth == kUnknownClassId) continue;
        const bool said = labels.at<std::uint16_t>(v, u) == blue, is = truth == blue;
        tp += said && is;
        fp += said && !is;
        fn += !said && is;
      }
    }
  }
  return tp / (tp + fp + fn);
}

// Mean over frames of each frame's mIoU (classes present in that frame's ground truth) of the
// sequence's labels/ against gt_labels/.
double MeanFrameMiou(const fs::path& sequence) {
  auto reader = OpenSequence(sequence);
  double sum = 0.0;
  int frames = 0;
  for (ReadResult r = reader->Next(); r.kind != ReadResult::Kind::kEnd; r = reader->Next()) {
    EXPECT_EQ(r.kind, ReadResult::Kind::kFrame) << r.reason;
    std::map<std::uint16_t, double> inter, truth_count, said_count;
    for (int v = 0; v < r.frame.gt_labels.rows; ++v) {
      for (int u = 0; u < r.frame.gt_labels.cols; ++u) {
        const std::uint16_t truth = r.frame.gt_labels.at<std::uint16_t>(v, u);
        if (truth == kUnknownClassId) continue;
        const std::uint16_t said = r.frame.labels.at<std::uint16_t>(v, u);
        truth_count[truth] += 1;
        said_count[said] += 1;
        if (said == truth) inter[truth] += 1;
      }
    }
    double miou = 0.0;
    for (const auto& [c, n] : truth_count) miou += inter[c] / (n + said_count[c] - inter[c]);
    sum += miou / truth_count.size();
    ++frames;
  }
  return sum / frames;
}

TEST(RealisticSegmentation, TheColourThresholdErrsOnTheLitNoisyRoom) {
  TempDir dir;
  YAML::Node fig45;  // the thesis_fig45 dataset, on fewer frames of the same orbit
  fig45["scene_options.distractor_objects"] = 4;
  fig45["trajectory.frames"] = 10;
  const double realistic = ColourThresholdBlueIoU(Generate(dir, "room_small.yaml", fig45));
  EXPECT_GT(realistic, 0.5);
  EXPECT_LT(realistic, 0.95);
  // The same orbit rendered matte, without lamp, highlights, camera or distractors: the
  // threshold is pixel-perfect, which is why the realistic render is needed.
  YAML::Node ideal;
  ideal["trajectory.frames"] = 10;
  ideal["camera_noise"] = "none";
  for (const char* key : {"render.point_light_intensity", "render.specular_weight",
                          "render.smooth_shading_crease_deg"}) {
    ideal[key] = 0.0;
  }
  ideal["render.ambient"] = RenderOptions{}.ambient;
  ideal["render.light_intensity"] = RenderOptions{}.light_intensity;
  EXPECT_DOUBLE_EQ(ColourThresholdBlueIoU(Generate(dir, "room_small.yaml", ideal)), 1.0);
}

TEST(RealisticSegmentation, CnnLikeNoiseLandsInItsMiouBandOnRoomAndReef) {
  for (const char* spec : {"indoor_room.yaml", "coral_reef.yaml"}) {
    TempDir dir;
    YAML::Node overrides;
    overrides["segmentation_noise"]["preset"] = "cnn_like";
    overrides["trajectory.frames"] = 12;
    const double miou = MeanFrameMiou(Generate(dir, spec, overrides));
    EXPECT_GT(miou, 0.6) << spec;
    EXPECT_LT(miou, 0.8) << spec;
  }
}

}  // namespace
}  // namespace reefmap
