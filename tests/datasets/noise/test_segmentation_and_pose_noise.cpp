#include <algorithm>
#include <cmath>
#include <optional>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "reefmap/datasets/noise/noise_presets.h"
#include "reefmap/datasets/noise/pose_drift.h"
#include "reefmap/datasets/noise/segmentation_noise.h"
#include "reefmap/datasets/trajectory/scripted_paths.h"
#include "support/expect_error.h"

namespace reefmap {
namespace {

ClassList ThreeClasses() {
  return ClassList({{0, "sand", 1, 1, 1}, {1, "rock", 2, 2, 2}, {5, "coral", 3, 3, 3}});
}

TEST(SegmentationNoise, ConfusionRatesMatchTheMatrix) {
  const cv::Mat labels(240, 320, CV_16UC1, cv::Scalar(1));  // all "rock"
  SegmentationNoiseOptions o;
  o.confusion_matrix = {{1.0, 0.0, 0.0}, {0.1, 0.7, 0.2}, {0.0, 0.0, 1.0}};
  for (int cell : {1, 8}) {
    o.confusion_cell_px = cell;
    std::mt19937_64 rng(21);
    SegmentationNoiseSummary s;
    const cv::Mat noisy = ApplySegmentationNoise(labels, ThreeClasses(), o, rng, &s);
    const double n = static_cast<double>(labels.total());
    // Per pixel: n = 76800, σ(rate) ≤ 0.0017; per 8×8 cell: 1200 cells, σ ≤ 0.014.
    const double tolerance = cell == 1 ? 0.01 : 0.05;
    EXPECT_NEAR(cv::countNonZero(noisy == 0) / n, 0.1, tolerance) << "cell " << cell;
    EXPECT_NEAR(cv::countNonZero(noisy == 1) / n, 0.7, tolerance) << "cell " << cell;
    EXPECT_NEAR(cv::countNonZero(noisy == 5) / n, 0.2, tolerance) << "cell " << cell;
    EXPECT_EQ(s.changed_confusion, labels.total() - cv::countNonZero(noisy == 1));
  }
}

TEST(SegmentationNoise, BoundaryShiftsMoveTheBorderByKPixels) {
  cv::Mat labels(40, 80, CV_16UC1, cv::Scalar(0));
  labels.colRange(40, 80).setTo(5);
  SegmentationNoiseOptions o;
  o.boundary_shifts = {{5, 3}};
  std::mt19937_64 rng(1);
  cv::Mat grown = ApplySegmentationNoise(labels, ThreeClasses(), o, rng);
  for (int u = 0; u < 80; ++u) EXPECT_EQ(grown.at<std::uint16_t>(20, u), u >= 37 ? 5 : 0) << u;
  o.boundary_shifts = {{5, -3}};
  cv::Mat shrunk = ApplySegmentationNoise(labels, ThreeClasses(), o, rng);
  for (int u = 0; u < 80; ++u) EXPECT_EQ(shrunk.at<std::uint16_t>(20, u), u >= 43 ? 5 : 0) << u;
}

TEST(SegmentationNoise, BlobsDropDiscsAndUnknownStaysUnknown) {
  cv::Mat labels(120, 160, CV_16UC1, cv::Scalar(0));
  labels.row(0).setTo(kUnknownClassId);
  SegmentationNoiseOptions o;
  o.confusion_matrix = {{0.0, 1.0, 0.0}, {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}};
  o.blobs_per_frame = 3;
  o.blob_min_radius_px = o.blob_max_radius_px = 10.0;
  std::mt19937_64 rng(4);
  SegmentationNoiseSummary s;
  const cv::Mat noisy = ApplySegmentationNoise(labels, ThreeClasses(), o, rng, &s);
  EXPECT_GT(s.changed_blobs, 100);
  EXPECT_LE(s.changed_blobs, 3 * 3.1416 * 11 * 11);
  EXPECT_EQ(cv::countNonZero(noisy == kUnknownClassId), 160 + s.changed_blobs -
                                                            cv::countNonZero(noisy.row(0) != kUnknownClassId));
  EXPECT_EQ(cv::countNonZero(noisy == 0), 0);  // every known pixel was confused to rock
}

ClassList FourClasses() {
  return ClassList({{0, "floor", 1, 1, 1}, {1, "wall", 2, 2, 2}, {2, "table", 3, 3, 3},
                    {7, "chair", 4, 4, 4}});
}

// Four vertical stripes, one per class.
cv::Mat Stripes(int w = 320, int h = 240) {
  cv::Mat labels(h, w, CV_16UC1);
  const std::uint16_t ids[4] = {0, 1, 2, 7};
  for (int u = 0; u < w; ++u) labels.col(u).setTo(ids[4 * u / w]);
  return labels;
}

// IoU of two masks (CV_8U, non-zero = set).
double MaskIoU(const cv::Mat& a, const cv::Mat& b) {
  const double inter = cv::countNonZero(a & b), uni = cv::countNonZero(a | b);
  return uni > 0 ? inter / uni : 0.0;
}

TEST(SegmentationNoise, SimilarClassConfusionGoesOnlyToTheGroupAtItsRate) {
  const cv::Mat labels = Stripes();
  SegmentationNoiseOptions o;
  o.similar_classes = {{"floor", "wall"}, {"table", "sofa"}};  // no sofa here: table stays alone
  o.similar_confusion = 0.25;
  o.confusion_scale_px = 8.0;
  SegmentationNoiseModel model(FourClasses(), o);
  ASSERT_EQ(model.similar_indices()[0], std::vector<int>({1}));
  ASSERT_EQ(model.similar_indices()[1], std::vector<int>({0}));
  EXPECT_TRUE(model.similar_indices()[2].empty());
  std::mt19937_64 rng(7);
  double floor_as_wall = 0.0, wall_as_floor = 0.0;
  const int frames = 20;
  for (int f = 0; f < frames; ++f) {
    SegmentationNoiseSummary s;
    const cv::Mat noisy = model.Apply(labels, rng, &s);
    const cv::Mat floor = labels == 0, wall = labels == 1, table = labels == 2, chair = labels == 7;
    floor_as_wall += cv::countNonZero(floor & (noisy == 1)) / double(cv::countNonZero(floor));
    wall_as_floor += cv::countNonZero(wall & (noisy == 0)) / double(cv::countNonZero(wall));
    // Floor and wall only swap with each other; the table and chair keep every pixel.
    EXPECT_EQ(cv::countNonZero(floor & (noisy != 0) & (noisy != 1)), 0);
    EXPECT_EQ(cv::countNonZero(wall & (noisy != 0) & (noisy != 1)), 0);
    EXPECT_EQ(cv::countNonZero(table & (noisy != 2)), 0);
    EXPECT_EQ(cv::countNonZero(chair & (noisy != 7)), 0);
    EXPECT_EQ(s.changed_confusion, cv::countNonZero(noisy != labels));
  }
  // The field's (1 − 0.25) quantile: a quarter of each confusable class, in patches.
  EXPECT_NEAR(floor_as_wall / frames, 0.25, 0.05);
  EXPECT_NEAR(wall_as_floor / frames, 0.25, 0.05);
}

TEST(SegmentationNoise, ConfusedPatchesAreContiguousAndPersistOverFrames) {
  const cv::Mat labels(240, 320, CV_16UC1, cv::Scalar(0));  // all floor
  SegmentationNoiseOptions o;
  o.similar_classes = {{"floor", "wall"}};
  o.similar_confusion = 0.2;
  o.confusion_scale_px = 12.0;
  const auto consecutive_overlap = [&](double rho) {
    o.temporal_correlation = rho;
    SegmentationNoiseModel model(FourClasses(), o);
    std::mt19937_64 rng(11);
    cv::Mat previous = model.Apply(labels, rng) == 1;
    double sum = 0.0;
    for (int f = 0; f < 10; ++f) {
      const cv::Mat now = model.Apply(labels, rng) == 1;
      sum += MaskIoU(previous, now);
      previous = now;
    }
    return sum / 10.0;
  };
  // Independent 20 % masks overlap by chance: IoU ≈ 0.2² / (0.4 − 0.04) ≈ 0.11.
  EXPECT_LT(consecutive_overlap(0.0), 0.2);
  EXPECT_GT(consecutive_overlap(0.9), 0.5);
  // Patches, not salt: most confused pixels have all four neighbours confused too.
  o.temporal_correlation = 0.0;
  SegmentationNoiseModel model(FourClasses(), o);
  std::mt19937_64 rng(12);
  const cv::Mat confused = model.Apply(labels, rng) == 1;
  cv::Mat eroded;
  cv::erode(confused, eroded, cv::Mat::ones(3, 3, CV_8U));
  EXPECT_GT(cv::countNonZero(eroded), 0.7 * cv::countNonZero(confused));
}

TEST(SegmentationNoise, PersistentBlobsOverlapBetweenFramesWhereFreshOnesDoNot) {
  const cv::Mat labels(240, 320, CV_16UC1, cv::Scalar(0));
  SegmentationNoiseOptions o;
  o.blobs_per_frame = 3;
  o.blob_min_radius_px = 10.0;
  o.blob_max_radius_px = 20.0;
  const auto consecutive_overlap = [&](double lifetime, double speed) {
    o.blob_lifetime_frames = lifetime;
    o.blob_speed_px = speed;
    SegmentationNoiseModel model(FourClasses(), o);
    std::mt19937_64 rng(5);
    cv::Mat previous = model.Apply(labels, rng) == kUnknownClassId;
    double sum = 0.0;
    const int frames = 40;
    for (int f = 0; f < frames; ++f) {
      const cv::Mat now = model.Apply(labels, rng) == kUnknownClassId;
      EXPECT_GT(cv::countNonZero(now), 0);
      sum += MaskIoU(previous, now);
      previous = now;
    }
    return sum / frames;
  };
  // Fresh blobs cover ~3 % of the image: consecutive masks barely touch.
  EXPECT_LT(consecutive_overlap(1.0, 0.0), 0.08);
  // Mean lifetime 10 frames: 90 % survive each step, moving 2 px (a fifth of the radius).
  EXPECT_GT(consecutive_overlap(10.0, 2.0), 0.6);
  // Survivors move: with speed the overlap is below the static one.
  EXPECT_LT(consecutive_overlap(10.0, 6.0), consecutive_overlap(10.0, 0.0));
}

TEST(SegmentationNoise, BoundaryDisplacementMovesLabelsOnlyNearBoundaries) {
  const cv::Mat labels = Stripes();
  SegmentationNoiseOptions o;
  o.boundary_error_px = 3.0;
  o.boundary_scale_px = 6.0;
  SegmentationNoiseModel model(FourClasses(), o);
  std::mt19937_64 rng(9);
  SegmentationNoiseSummary s;
  const cv::Mat noisy = model.Apply(labels, rng, &s);
  const cv::Mat changed = noisy != labels;
  EXPECT_EQ(s.changed_boundary, cv::countNonZero(changed));
  // The stripes' borders are at u = 80, 160, 240; displacements of σ = 3 px stay within 6σ.
  int near = 0;
  for (int v = 0; v < labels.rows; ++v) {
    for (int u = 0; u < labels.cols; ++u) {
      if (!changed.at<std::uint8_t>(v, u)) continue;
      const int distance = std::min({std::abs(u - 80), std::abs(u - 160), std::abs(u - 240)});
      ASSERT_LE(distance, 18) << u << ", " << v;
      if (distance <= 6) ++near;
    }
  }
  EXPECT_GT(cv::countNonZero(changed), 3 * 240);  // every border wanders
  EXPECT_GT(near, 0.9 * cv::countNonZero(changed));
}

// The classes of a room, and a still 320×240 view of it: wall above floor, a piece of
// furniture, another object and a blue one.
ClassList RoomClasses() {
  return ClassList({{0, "floor", 1, 1, 1}, {1, "wall", 2, 2, 2}, {2, "furniture", 3, 3, 3},
                    {3, "other_object", 4, 4, 4}, {4, "blue_object", 5, 5, 5}});
}

cv::Mat RoomLikeView() {
  cv::Mat labels(240, 320, CV_16UC1, cv::Scalar(1));
  labels.rowRange(140, 240).setTo(0);
  labels(cv::Rect(40, 90, 90, 80)).setTo(2);
  labels(cv::Rect(170, 120, 50, 40)).setTo(3);
  labels(cv::Rect(240, 100, 40, 60)).setTo(4);
  return labels;
}

// The whole cnn_like preset on a room-like view that stays still: a CNN's errors on one view
// recur in the next (persisting patches, blobs that drift, boundaries that wander back and
// forth), so the error masks of consecutive frames overlap far more than those of two
// independent runs of the same preset on the same frame — which still share the boundaries and
// the confusable classes.
TEST(SegmentationNoise, CnnLikeErrorsRecurInConsecutiveFrames) {
  const ClassList room = RoomClasses();
  const cv::Mat labels = RoomLikeView();
  const std::optional<SegmentationNoiseOptions> preset = SegmentationNoisePreset("cnn_like");
  ASSERT_TRUE(preset.has_value());
  SegmentationNoiseModel a(room, *preset), b(room, *preset);
  std::mt19937_64 rng_a(31), rng_b(32);
  cv::Mat previous = a.Apply(labels, rng_a) != labels;
  double consecutive = 0.0, independent = 0.0, error_rate = 0.0;
  const int frames = 12;
  for (int f = 0; f < frames; ++f) {
    const cv::Mat now = a.Apply(labels, rng_a) != labels;
    const cv::Mat other = b.Apply(labels, rng_b) != labels;
    consecutive += MaskIoU(previous, now) / frames;
    independent += MaskIoU(now, other) / frames;
    error_rate += cv::countNonZero(now) / double(labels.total()) / frames;
    previous = now;
  }
  EXPECT_GT(error_rate, 0.05);  // the preset errs on a good share of the pixels
  EXPECT_LT(error_rate, 0.3);
  EXPECT_GT(consecutive, 0.35);  // measured 0.51 against 0.09
  EXPECT_GT(consecutive, 3.0 * independent) << consecutive << " vs " << independent;
}

// Each of cnn_like's three error sources at its documented size, on the still room-like view: a
// band test of the mIoU alone lets any one of them halve, double or vanish. Interior pixels
// (more than 12 px from every class boundary) see only the similar-class patches (about 10 % of
// each class) and the random-class blobs (3 live discs of radius 8–30 px); the boundary band
// sees the displacement field (σ = 3 px per axis) on top.
TEST(SegmentationNoise, CnnLikeHasEachErrorSourceAtItsDocumentedSize) {
  const ClassList room = RoomClasses();
  const cv::Mat labels = RoomLikeView();
  // Distance of every pixel to the nearest pixel with a 4-neighbour of another class.
  cv::Mat not_boundary(labels.size(), CV_8U, cv::Scalar(255));
  for (int v = 0; v < labels.rows; ++v) {
    for (int u = 0; u < labels.cols; ++u) {
      const std::uint16_t l = labels.at<std::uint16_t>(v, u);
      const bool edge = (u + 1 < labels.cols && labels.at<std::uint16_t>(v, u + 1) != l) ||
                        (v + 1 < labels.rows && labels.at<std::uint16_t>(v + 1, u) != l) ||
                        (u > 0 && labels.at<std::uint16_t>(v, u - 1) != l) ||
                        (v > 0 && labels.at<std::uint16_t>(v - 1, u) != l);
      if (edge) not_boundary.at<std::uint8_t>(v, u) = 0;
    }
  }
  cv::Mat distance;
  cv::distanceTransform(not_boundary, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  // The groups as the preset's documentation names them: planar structure, objects.
  const auto group = [](std::uint16_t id) { return id <= 1 ? 0 : 1; };

  SegmentationNoiseModel model(room, *SegmentationNoisePreset("cnn_like"));
  std::mt19937_64 rng(7);
  const int frames = 24;
  double interior = 0, in_group = 0, out_of_group = 0, band = 0, band_errors = 0, outer = 0,
         outer_errors = 0, patch_overlap = 0;
  cv::Mat previous_patches;
  for (int f = 0; f < frames; ++f) {
    const cv::Mat noisy = model.Apply(labels, rng);
    cv::Mat patches(labels.size(), CV_8U, cv::Scalar(0));
    for (int v = 0; v < labels.rows; ++v) {
      for (int u = 0; u < labels.cols; ++u) {
        const std::uint16_t t = labels.at<std::uint16_t>(v, u), n = noisy.at<std::uint16_t>(v, u);
        const float d = distance.at<float>(v, u);
        if (d > 12.0f) {
          ++interior;
          in_group += n != t && group(n) == group(t);
          if (n != t && group(n) == group(t)) patches.at<std::uint8_t>(v, u) = 255;
          out_of_group += n != t && group(n) != group(t);
        } else if (d <= 1.0f) {
          ++band;
          band_errors += n != t;
        } else if (d > 3.0f && d <= 5.0f) {
          ++outer;
          outer_errors += n != t;
        }
      }
    }
    if (f > 0) patch_overlap += MaskIoU(previous_patches, patches) / (frames - 1);
    previous_patches = patches;
  }
  const double in_group_rate = in_group / interior, blob_px_per_frame = out_of_group / frames;
  const double interior_rate = (in_group + out_of_group) / interior;
  const double boundary_excess = outer_errors / outer - interior_rate;
  // Similar-class patches: 10 % of each class, plus the blobs that drew a class of the group.
  EXPECT_GT(in_group_rate, 0.10);  // measured 0.137; with similar_confusion 0.05: 0.079
  EXPECT_LT(in_group_rate, 0.18);  // with 0.20: 0.248
  // Blobs: 3 discs of mean area π·E[r²] = π·401 ≈ 1260 px, more than half of them of a class
  // outside the group of what they cover: ≈ 2000–3000 px per frame.
  EXPECT_GT(blob_px_per_frame, 1500.0);  // measured 2576; with 1 blob: 498; radius 8–15: 763
  EXPECT_LT(blob_px_per_frame, 4000.0);
  // Boundaries: 3–5 px from a boundary, a displacement of σ = 3 px still reaches across it on a
  // few percent of the pixels beyond the interior's rate; σ = 1.5 px almost never does.
  EXPECT_GT(boundary_excess, 0.025);  // measured 0.049; with σ = 1.5 px: 0.009
  EXPECT_LT(boundary_excess, 0.09);   // with σ = 6 px: 0.155
  // The patches last about 5 frames (temporal_correlation 0.8): consecutive frames share many
  // of them, where independent 14 % masks would overlap by IoU ≈ 0.08.
  EXPECT_GT(patch_overlap, 0.25) << patch_overlap;  // measured 0.37; with correlation 0: 0.085
  // Right next to a boundary the displacement errs far more often than inside.
  EXPECT_GT(band_errors / band, interior_rate + 0.2);  // measured 0.47 against 0.18
}

TEST(SegmentationNoise, NewFieldsAreValidatedByName) {
  using testing::ExpectInputError;
  const cv::Mat labels = Stripes(40, 30);
  const auto expect_invalid = [&](const SegmentationNoiseOptions& o, const std::string& field) {
    ExpectInputError([&] { SegmentationNoiseModel(FourClasses(), o); }, {"segmentation_noise." + field});
  };
  SegmentationNoiseOptions o;
  o.blob_lifetime_frames = 0.5;
  expect_invalid(o, "blob_lifetime_frames");
  o = {};
  o.blob_speed_px = -1.0;
  expect_invalid(o, "blob_speed_px");
  o = {};
  o.similar_confusion = 1.0;
  o.similar_classes = {{"floor", "wall"}};
  expect_invalid(o, "similar_confusion");
  o = {};
  o.similar_confusion = 0.1;
  expect_invalid(o, "similar_confusion");  // without groups
  o = {};
  o.similar_classes = {{"floor"}};
  expect_invalid(o, "similar_classes group 0");
  o = {};
  o.confusion_scale_px = 0.0;
  expect_invalid(o, "confusion_scale_px");
  o = {};
  o.boundary_error_px = -2.0;
  expect_invalid(o, "boundary_error_px");
  o = {};
  o.boundary_scale_px = std::nan("");
  expect_invalid(o, "boundary_scale_px");
  o = {};
  o.temporal_correlation = 1.0;
  expect_invalid(o, "temporal_correlation");
  // Groups that name none of the sequence's classes in pairs: the preset does not fit it.
  o = {};
  o.similar_classes = {{"sand", "rock"}, {"floor", "coral"}};
  o.similar_confusion = 0.1;
  ExpectInputError([&] { SegmentationNoiseModel(FourClasses(), o); },
                   {"segmentation_noise.similar_classes", "no group", "floor, wall, table, chair"});
}

TEST(SegmentationNoise, RejectsMismatchedInput) {
  using testing::ExpectInputError;
  const cv::Mat labels(10, 10, CV_16UC1, cv::Scalar(3));
  std::mt19937_64 rng(1);
  ExpectInputError([&] { ApplySegmentationNoise(labels, ThreeClasses(), {}, rng); },
                   {"label 3", "not in the class list"});
  SegmentationNoiseOptions o;
  o.confusion_matrix = {{0.5, 0.4}, {0.0, 1.0}};
  ExpectInputError([&] { ApplySegmentationNoise(labels, ThreeClasses(), o, rng); },
                   {"confusion_matrix row 0", "sums to"});
  o.confusion_matrix = {{1.0}};
  ExpectInputError([&] { ApplySegmentationNoise(cv::Mat(10, 10, CV_16UC1, cv::Scalar(0)), ThreeClasses(), o, rng); },
                   {"1 rows", "3 classes"});
}

TEST(ClassProbabilities, SoftmaxWithTemperature) {
  cv::Mat labels(20, 30, CV_16UC1, cv::Scalar(5));
  labels.at<std::uint16_t>(0, 0) = kUnknownClassId;
  ClassProbabilityOptions o;
  o.logit_sigma = 0.0;
  o.confidence_logit = 2.0;
  std::mt19937_64 rng(1);
  for (double temperature : {0.5, 1.0, 4.0}) {
    o.temperature = temperature;
    const cv::Mat p = MakeClassProbabilities(labels, ThreeClasses(), o, rng);
    ASSERT_EQ(p.type(), CV_32FC3);
    const cv::Vec3f q = p.at<cv::Vec3f>(5, 5);
    const double e = std::exp(2.0 / temperature);
    EXPECT_NEAR(q[2], e / (e + 2.0), 1e-6);
    EXPECT_NEAR(q[0] + q[1] + q[2], 1.0, 1e-6);
    EXPECT_NEAR(p.at<cv::Vec3f>(0, 0)[1], 1.0 / 3.0, 1e-6);
  }
  // With logit noise the labelled class still wins most pixels, more so with a larger margin.
  o.temperature = 1.0;
  o.logit_sigma = 1.0;
  auto win_rate = [&](double margin) {
    o.confidence_logit = margin;
    std::mt19937_64 r(2);
    const cv::Mat p = MakeClassProbabilities(labels, ThreeClasses(), o, r);
    int wins = 0;
    for (int v = 1; v < p.rows; ++v) {
      for (int u = 0; u < p.cols; ++u) {
        const cv::Vec3f q = p.at<cv::Vec3f>(v, u);
        wins += q[2] > q[0] && q[2] > q[1];
      }
    }
    return wins / 570.0;
  };
  EXPECT_LT(win_rate(0.5), win_rate(3.0));
  EXPECT_GT(win_rate(3.0), 0.9);
}

TEST(PoseDrift, TranslationRandomWalkHasStatedSigma) {
  StraightLineOptions line;
  line.start_m = {0, 0, 2};
  line.end_m = {10, 0, 2};
  line.timing.speed_mps = 1.0;
  line.timing.frame_rate_hz = 10.0;
  const Trajectory gt = MakeStraightLine(line);
  PoseDriftOptions o;
  o.translation_sigma_m_per_sqrt_m = 0.05;
  o.yaw_sigma_rad_per_sqrt_m = 0.0;
  // 400 seeds × 3 axes = 1200 end-point errors: σ's relative standard error ≈ 2 %.
  double sum = 0, sum2 = 0;
  int n = 0;
  for (std::uint64_t seed = 0; seed < 400; ++seed) {
    std::mt19937_64 rng(seed);
    const Trajectory odo = ApplyPoseDrift(gt, o, rng);
    ASSERT_EQ(odo.size(), gt.size());
    EXPECT_TRUE(odo.front().T.isApprox(gt.front().T, 0.0));
    EXPECT_EQ(odo.back().stamp, gt.back().stamp);
    const Eigen::Vector3d e = odo.back().T.translation() - gt.back().T.translation();
    for (int k = 0; k < 3; ++k, ++n) {
      sum += e[k];
      sum2 += e[k] * e[k];
    }
  }
  const double expected = 0.05 * std::sqrt(10.0);
  const double mean = sum / n, sigma = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(sigma, expected, 0.08 * expected);
  EXPECT_NEAR(mean, 0.0, 4.0 * expected / std::sqrt(n));
}

TEST(PoseDrift, YawRandomWalkHasStatedSigma) {
  StraightLineOptions line;
  line.start_m = {0, 0, 2};
  line.end_m = {8, 0, 2};
  const Trajectory gt = MakeStraightLine(line);
  PoseDriftOptions o;
  o.translation_sigma_m_per_sqrt_m = 0.0;
  o.yaw_sigma_rad_per_sqrt_m = 0.01;
  double sum2 = 0;
  const int runs = 800;  // σ's relative standard error ≈ 2.5 %
  for (int seed = 0; seed < runs; ++seed) {
    std::mt19937_64 rng(seed);
    const Trajectory odo = ApplyPoseDrift(gt, o, rng);
    const Eigen::Matrix3d dR = odo.back().T.rotation() * gt.back().T.rotation().transpose();
    const double yaw = std::atan2(dR(1, 0), dR(0, 0));
    sum2 += yaw * yaw;
    // Yaw error about world z only: the vertical stays vertical.
    EXPECT_NEAR(dR(2, 2), 1.0, 1e-9);
  }
  const double expected = 0.01 * std::sqrt(8.0);
  EXPECT_NEAR(std::sqrt(sum2 / runs), expected, 0.1 * expected);
}

}  // namespace
}  // namespace reefmap
