// Segmentation errors on generated sequences, measured on the shipped specs: the colour
// threshold errs on the lit, noisy room with distractors (and is exact on a matte, noiseless
// render), its false blues win no superpixel vote on the room without distractors (why the map's
// blue precision there is exactly 100 %), and the cnn_like label-noise preset lands in its
// per-frame mIoU band on the comparison's room and reef.

#include <map>

#include <gtest/gtest.h>

#include "reefmap/core/segmentation/colour_threshold.h"
#include "reefmap/core/superpixel/slic.h"
#include "reefmap/core/superpixel/slic_options.h"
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

// What the binary log-odds map sees of the colour threshold: one vote per superpixel (the
// surfel mapper's SLIC with its default options), blue when more than half of its pixels are.
struct SuperpixelVotes {
  double false_blue_pixels = 0.0;       // pixels the threshold calls blue on non-blue truth
  double blue_pixels = 0.0;             // pixels the threshold calls blue
  int false_blue_superpixels = 0;       // blue votes on superpixels mostly of non-blue truth
  int blue_superpixels = 0;             // blue votes
};

SuperpixelVotes VoteColourThreshold(const fs::path& sequence) {
  auto reader = OpenSequence(sequence);
  const SequenceInfo& info = reader->info();
  const std::uint16_t blue = info.classes[*info.classes.IndexOfName("blue_object")].id;
  ColourThresholdOptions threshold;
  threshold.object_class_id = blue;
  threshold.background_class_id = info.classes[*info.classes.IndexOfName("floor")].id;
  const SlicSuperpixels slic{SlicOptions{}};
  SuperpixelVotes votes;
  for (ReadResult r = reader->Next(); r.kind != ReadResult::Kind::kEnd; r = reader->Next()) {
    EXPECT_EQ(r.kind, ReadResult::Kind::kFrame) << r.reason;
    cv::Mat labels;
    EXPECT_TRUE(SegmentByColourThreshold(r.frame.rgb, threshold, r.index, &labels).ok());
    const SuperpixelImage sp = slic.Compute(r.frame.rgb, r.frame.depth_m, info.camera);
    std::vector<int> said(sp.superpixels.size(), 0), truly(sp.superpixels.size(), 0),
        total(sp.superpixels.size(), 0);
    for (int v = 0; v < labels.rows; ++v) {
      for (int u = 0; u < labels.cols; ++u) {
        const bool said_blue = labels.at<std::uint16_t>(v, u) == blue;
        const bool is_blue = r.frame.gt_labels.at<std::uint16_t>(v, u) == blue;
        votes.blue_pixels += said_blue;
        votes.false_blue_pixels += said_blue && !is_blue;
        const std::int32_t k = sp.assignment[std::size_t(v) * labels.cols + u];
        if (k < 0) continue;
        said[k] += said_blue;
        truly[k] += is_blue;
        ++total[k];
      }
    }
    for (std::size_t k = 0; k < total.size(); ++k) {
      if (2 * said[k] <= total[k]) continue;
      ++votes.blue_superpixels;
      votes.false_blue_superpixels += 2 * truly[k] <= total[k];
    }
  }
  return votes;
}

// Why thesis_as_published's map reads a blue precision of exactly 100 %: on the room without
// distractors the colour threshold's false blue pixels (noise, demosaicing fringes and
// highlights on the edges of blue objects, about 2 % of its blue pixels) are scattered, so no
// superpixel has a majority of them and the map never gets a blue vote where there is no blue.
// With thesis_fig45's distractors whole superpixels of the navy one vote blue.
TEST(RealisticSegmentation, TheThresholdsFalseBluesOnTheRoomWinNoSuperpixelVoteUnlessDistractorsAreThere) {
  TempDir dir;
  YAML::Node overrides;
  overrides["trajectory.frames"] = 6;
  const SuperpixelVotes plain = VoteColourThreshold(Generate(dir, "room_small.yaml", overrides));
  EXPECT_GT(plain.false_blue_pixels, 0.01 * plain.blue_pixels) << "the threshold errs per pixel";
  EXPECT_GT(plain.blue_superpixels, 100);
  EXPECT_EQ(plain.false_blue_superpixels, 0) << "of " << plain.blue_superpixels << " blue votes";
  overrides["scene_options.distractor_objects"] = 4;
  const SuperpixelVotes distracted = VoteColourThreshold(Generate(dir, "room_small.yaml", overrides));
  EXPECT_GT(distracted.false_blue_superpixels, 0.02 * distracted.blue_superpixels)
      << distracted.false_blue_superpixels << " of " << distracted.blue_superpixels;
}

}  // namespace
}  // namespace reefmap
