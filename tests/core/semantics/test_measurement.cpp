// Per-superpixel measurements: label histograms and mean probabilities against a direct
// reference, and every bad-input case: unknown and out-of-range labels, wrong image type and size,
// empty class list, bad superpixel ids, probabilities that do not sum to one or are not finite.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "reefmap/core/semantics/measurement.h"

namespace reefmap {
namespace {

constexpr int kWidth = 37;
constexpr int kHeight = 23;
constexpr std::size_t kFrame = 7;

ClassList ThreeClasses() {
  return ClassList({{4, "sand", 1, 2, 3}, {9, "coral", 4, 5, 6}, {2, "rock", 7, 8, 9}});
}

// Random superpixel ids (some −1) with runs, like a real segmentation.
SuperpixelImage RandomSuperpixels(std::mt19937_64& rng, int count) {
  SuperpixelImage sp;
  sp.width = kWidth;
  sp.height = kHeight;
  sp.superpixels.resize(count);
  std::uniform_int_distribution<int> id(-1, count - 1), keep(0, 3);
  int current = 0;
  for (int i = 0; i < kWidth * kHeight; ++i) {
    if (keep(rng) == 0) current = id(rng);
    sp.assignment.push_back(current);
  }
  return sp;
}

cv::Mat RandomLabels(std::mt19937_64& rng) {
  const std::uint16_t ids[] = {4, 9, 2, kUnknownClassId};
  std::uniform_int_distribution<int> pick(0, 3), keep(0, 2);
  cv::Mat labels(kHeight, kWidth, CV_16UC1);
  std::uint16_t current = 4;
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      if (keep(rng) == 0) current = ids[pick(rng)];
      labels.at<std::uint16_t>(v, u) = current;
    }
  }
  return labels;
}

bool HoldsNoObservation(const SemanticMeasurements& m) {
  for (std::uint32_t n : m.num_pixels) {
    if (n != 0) return false;
  }
  return true;
}

void ExpectError(const Status& s, const std::string& fragment) {
  ASSERT_FALSE(s.ok()) << "expected an error containing '" << fragment << "'";
  EXPECT_NE(s.message().find(fragment), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("frame 7"), std::string::npos) << s.message();
}

TEST(LabelHistograms, MatchAPixelByPixelReference) {
  std::mt19937_64 rng(5);
  const ClassList classes = ThreeClasses();
  const SuperpixelImage sp = RandomSuperpixels(rng, 40);
  const cv::Mat labels = RandomLabels(rng);
  SemanticMeasurements m;
  ASSERT_TRUE(BuildLabelHistograms(sp, labels, classes, kFrame, &m).ok());

  std::vector<double> counts(40 * 3, 0.0);
  std::vector<std::uint32_t> pixels(40, 0);
  std::size_t unknown = 0, unassigned = 0;
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      const int s = sp.assignment[v * kWidth + u];
      const std::uint16_t id = labels.at<std::uint16_t>(v, u);
      if (s < 0) {
        ++unassigned;
      } else if (id == kUnknownClassId) {
        ++unknown;
      } else {
        counts[s * 3 + *classes.IndexOfId(id)] += 1.0;
        ++pixels[s];
      }
    }
  }
  EXPECT_EQ(m.kind, MeasurementKind::kLabelHistogram);
  EXPECT_EQ(m.frame_index, kFrame);
  EXPECT_EQ(m.num_classes, 3);
  ASSERT_EQ(m.size(), 40u);
  for (int s = 0; s < 40; ++s) {
    EXPECT_EQ(m.num_pixels[s], pixels[s]) << "superpixel " << s;
    for (int c = 0; c < 3; ++c) EXPECT_EQ(m.row(s)[c], counts[s * 3 + c]) << s << "/" << c;
  }
  EXPECT_EQ(m.num_unknown_pixels, unknown);
  EXPECT_EQ(m.num_unassigned_pixels, unassigned);
  EXPECT_GT(unknown, 0u);
  EXPECT_GT(unassigned, 0u);
}

void ExpectSameMeasurements(const SemanticMeasurements& a, const SemanticMeasurements& b) {
  EXPECT_EQ(a.num_classes, b.num_classes);
  EXPECT_EQ(a.values, b.values);
  EXPECT_EQ(a.num_pixels, b.num_pixels);
  EXPECT_EQ(a.num_unknown_pixels, b.num_unknown_pixels);
  EXPECT_EQ(a.num_unassigned_pixels, b.num_unassigned_pixels);
}

// A mapper keeps one builder for the whole run; its cached id table and counters must never
// leak one frame into the next when the class list, the superpixel count or an error intervene.
TEST(LabelHistograms, ReusedBuilderEqualsAFreshBuildEveryFrame) {
  std::mt19937_64 rng(8);
  const ClassList three = ThreeClasses();
  const ClassList reordered({{9, "coral", 4, 5, 6}, {2, "rock", 7, 8, 9}, {4, "sand", 1, 2, 3}});
  const ClassList with_more({{4, "sand", 1, 2, 3}, {9, "coral", 4, 5, 6}, {2, "rock", 7, 8, 9},
                             {700, "kelp", 0, 0, 0}});
  LabelHistogramBuilder builder;
  const struct {
    const ClassList* classes;
    int num_superpixels;
    bool corrupt;
  } frames[] = {{&three, 40, false}, {&three, 40, false},     {&three, 7, false},
                {&reordered, 7, false}, {&with_more, 90, false}, {&three, 90, true},
                {&three, 90, false}, {&three, 1, false},
                // Past 16-bit indices: the validation's scalar path.
                {&three, 40000, false}, {&three, 40000, true}};
  for (const auto& f : frames) {
    SuperpixelImage sp = RandomSuperpixels(rng, f.num_superpixels);
    const cv::Mat labels = RandomLabels(rng);
    if (f.corrupt) sp.assignment[5] = f.num_superpixels;
    SemanticMeasurements reused, fresh;
    const Status a = builder.Build(sp, labels, *f.classes, kFrame, &reused);
    const Status b = BuildLabelHistograms(sp, labels, *f.classes, kFrame, &fresh);
    ASSERT_EQ(a.ok(), !f.corrupt) << a.message();
    ASSERT_EQ(b.ok(), !f.corrupt) << b.message();
    ExpectSameMeasurements(reused, fresh);
    if (f.corrupt) {
      EXPECT_TRUE(HoldsNoObservation(reused));
    }
  }
}

TEST(LabelHistograms, BadInputsAreClearErrors) {
  std::mt19937_64 rng(6);
  const ClassList classes = ThreeClasses();
  const SuperpixelImage sp = RandomSuperpixels(rng, 10);
  cv::Mat labels = RandomLabels(rng);
  SemanticMeasurements m;

  ASSERT_TRUE(BuildLabelHistograms(sp, labels, classes, kFrame, &m).ok());
  labels.at<std::uint16_t>(2, 3) = 5;  // not in the list (ids are 2, 4, 9)
  ExpectError(BuildLabelHistograms(sp, labels, classes, kFrame, &m),
              "pixel (u=3, v=2) has class id 5, which is not in the class list");
  labels.at<std::uint16_t>(2, 3) = 60000;  // beyond every id
  EXPECT_TRUE(HoldsNoObservation(m)) << "an error must not leave the previous frame behind";
  ExpectError(BuildLabelHistograms(sp, labels, classes, kFrame, &m), "class id 60000");
  labels.at<std::uint16_t>(2, 3) = 4;

  cv::Mat as_8u;
  labels.convertTo(as_8u, CV_8U);
  ExpectError(BuildLabelHistograms(sp, as_8u, classes, kFrame, &m), "CV_16UC1");
  ExpectError(BuildLabelHistograms(sp, cv::Mat(), classes, kFrame, &m), "CV_16UC1");
  ExpectError(BuildLabelHistograms(sp, labels(cv::Rect(0, 0, 20, 10)), classes, kFrame, &m),
              "label image is 20x10, superpixel image is 37x23");
  ExpectError(BuildLabelHistograms(sp, labels, ClassList(), kFrame, &m), "0 classes");

  SuperpixelImage short_assignment = sp;
  short_assignment.assignment.pop_back();
  ExpectError(BuildLabelHistograms(short_assignment, labels, classes, kFrame, &m),
              "assignment has 850 entries");
  SuperpixelImage out_of_range = sp;
  out_of_range.assignment[kWidth + 1] = 10;
  ExpectError(BuildLabelHistograms(out_of_range, labels, classes, kFrame, &m),
              "assignment at pixel (u=1, v=1) is 10, outside -1..9");
  out_of_range.assignment[kWidth + 1] = -3;
  ExpectError(BuildLabelHistograms(out_of_range, labels, classes, kFrame, &m), "is -3");
  // Beyond 16 bits (the vectorised check packs indices with saturation) and in a row's tail.
  for (const std::int32_t bad : {70000, -70000, std::numeric_limits<std::int32_t>::min(),
                                 std::numeric_limits<std::int32_t>::max()}) {
    out_of_range.assignment[kWidth + 1] = bad;
    ExpectError(BuildLabelHistograms(out_of_range, labels, classes, kFrame, &m),
                "(u=1, v=1) is " + std::to_string(bad));
  }
  out_of_range.assignment[kWidth + 1] = 0;
  out_of_range.assignment[3 * kWidth + kWidth - 1] = 10;
  ExpectError(BuildLabelHistograms(out_of_range, labels, classes, kFrame, &m),
              "(u=36, v=3) is 10");
}

cv::Mat RandomProbabilities(std::mt19937_64& rng, int k) {
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  cv::Mat p(kHeight, kWidth, CV_32FC(k));
  for (int v = 0; v < kHeight; ++v) {
    float* px = p.ptr<float>(v);
    for (int u = 0; u < kWidth; ++u, px += k) {
      float total = 0.0f;
      for (int c = 0; c < k; ++c) total += px[c] = unit(rng);
      for (int c = 0; c < k; ++c) px[c] /= total;
    }
  }
  return p;
}

TEST(ProbabilityMeasurements, AreTheMeanOverEachSuperpixel) {
  std::mt19937_64 rng(8);
  const int k = 5;
  const SuperpixelImage sp = RandomSuperpixels(rng, 30);
  const cv::Mat p = RandomProbabilities(rng, k);
  SemanticMeasurements m;
  ASSERT_TRUE(BuildProbabilityMeasurements(sp, p, k, MeasurementOptions(), kFrame, &m).ok());
  EXPECT_EQ(m.kind, MeasurementKind::kProbabilities);
  std::vector<double> sums(30 * k, 0.0);
  std::vector<int> pixels(30, 0);
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      const int s = sp.assignment[v * kWidth + u];
      if (s < 0) continue;
      ++pixels[s];
      for (int c = 0; c < k; ++c) sums[s * k + c] += p.ptr<float>(v)[u * k + c];
    }
  }
  for (int s = 0; s < 30; ++s) {
    ASSERT_EQ(m.num_pixels[s], std::uint32_t(pixels[s]));
    for (int c = 0; c < k; ++c) {
      const double expected = pixels[s] > 0 ? sums[s * k + c] / pixels[s] : 0.0;
      EXPECT_NEAR(m.row(s)[c], expected, 1e-5) << s << "/" << c;
    }
  }
}

TEST(ProbabilityMeasurements, BadInputsAreClearErrors) {
  std::mt19937_64 rng(9);
  const SuperpixelImage sp = RandomSuperpixels(rng, 10);
  const MeasurementOptions options;
  SemanticMeasurements m;
  cv::Mat p = RandomProbabilities(rng, 4);

  ExpectError(BuildProbabilityMeasurements(sp, p, 3, options, kFrame, &m),
              "probability image has 4 channels, the class list has 3 classes");
  ExpectError(BuildProbabilityMeasurements(sp, p(cv::Rect(0, 0, 30, 23)), 4, options, kFrame, &m),
              "probability image is 30x23");
  cv::Mat as_64f;
  p.convertTo(as_64f, CV_64F);
  ExpectError(BuildProbabilityMeasurements(sp, as_64f, 4, options, kFrame, &m), "CV_32F");

  float* px = p.ptr<float>(5) + 6 * 4;
  px[0] += 0.1f;  // sums to 1.1
  ExpectError(BuildProbabilityMeasurements(sp, p, 4, options, kFrame, &m),
              "pixel (u=6, v=5) sums to 1.1");
  EXPECT_TRUE(HoldsNoObservation(m));
  px[0] -= 0.1f;
  const float saved = px[2];
  px[2] = -0.2f;
  ExpectError(BuildProbabilityMeasurements(sp, p, 4, options, kFrame, &m),
              "pixel (u=6, v=5) channel 2 is -0.2, outside [0, 1]");
  px[2] = std::numeric_limits<float>::quiet_NaN();
  ExpectError(BuildProbabilityMeasurements(sp, p, 4, options, kFrame, &m), "channel 2 is nan");
  px[2] = saved;
  ASSERT_TRUE(BuildProbabilityMeasurements(sp, p, 4, options, kFrame, &m).ok());

  MeasurementOptions bad;
  bad.probability_sum_tolerance = -1.0f;
  const Status s = BuildProbabilityMeasurements(sp, p, 4, bad, kFrame, &m);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("measurement.probability_sum_tolerance"), std::string::npos);
}

TEST(ProbabilityMeasurements, ToleranceIsHonoured) {
  std::mt19937_64 rng(10);
  const SuperpixelImage sp = RandomSuperpixels(rng, 10);
  cv::Mat p = RandomProbabilities(rng, 2);
  p.ptr<float>(0)[0] += 0.005f;  // 0.5 % off
  SemanticMeasurements m;
  EXPECT_TRUE(BuildProbabilityMeasurements(sp, p, 2, MeasurementOptions(), kFrame, &m).ok());
  MeasurementOptions strict;
  strict.probability_sum_tolerance = 1e-3f;
  EXPECT_FALSE(BuildProbabilityMeasurements(sp, p, 2, strict, kFrame, &m).ok());
}

}  // namespace
}  // namespace reefmap
