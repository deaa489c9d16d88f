// Segmentation source `files`: label images, probability images (.npy) and binary
// masks from any segmenter, matched to frames by rgb stem or index, through a class map.

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "reefmap/core/baselines/pixel_surfel_mapper.h"
#include "reefmap/datasets/io/image_io.h"
#include "reefmap/datasets/io/npy_io.h"
#include "reefmap/datasets/sequence_reader.h"
#include "reefmap/datasets/sequence_writer.h"
#include "reefmap/experiments/experiment_config.h"
#include "reefmap/experiments/map_sequence.h"
#include "reefmap/experiments/mapper_registry.h"
#include "reefmap/experiments/segmentation_source.h"
#include "support/expect_error.h"
#include "support/temp_dir.h"

namespace reefmap {
namespace {

namespace fs = std::filesystem;
using testing::ExpectInputError;
using testing::TempDir;
using testing::WriteTextFile;

const ClassList kClasses({{10, "floor"}, {13, "blue_object"}, {4, "sand"}});
constexpr int kWidth = 32, kHeight = 24;

PinholeCamera Camera() {
  PinholeCamera c;
  c.fx = c.fy = 30.0;
  c.cx = 15.5;
  c.cy = 11.5;
  c.width = kWidth;
  c.height = kHeight;
  return c;
}

// A fronto-parallel plane 1 m ahead at the identity pose, with the sequence's own labels (floor).
Frame PlaneFrame(std::size_t index, const std::string& rgb_path = "") {
  Frame f;
  f.index = index;
  f.stamp = 0.1 * double(index + 1);
  f.has_pose = true;
  f.rgb = cv::Mat(kHeight, kWidth, CV_8UC3, cv::Scalar(90, 90, 90));
  f.depth_m = cv::Mat(kHeight, kWidth, CV_32FC1, cv::Scalar(1.0f));
  f.labels = cv::Mat(kHeight, kWidth, CV_16UC1, cv::Scalar(10));
  f.rgb_path = rgb_path;
  return f;
}

// The segmenter's ids: 0 left of u = 12, 255 for u in 12..15, 7 from u = 16.
cv::Mat CnnLabels(int type = CV_16UC1) {
  cv::Mat ids(kHeight, kWidth, type, cv::Scalar(0));
  ids(cv::Rect(12, 0, 4, kHeight)).setTo(255);
  ids(cv::Rect(16, 0, 16, kHeight)).setTo(7);
  return ids;
}

struct Fixture {
  TempDir dir;
  Fixture() {
    fs::create_directories(dir / "cnn");
    WriteTextFile(dir / "labels_map.yaml", "# CNN output id -> class\n0: floor\n7: blue_object\n255: ignore\n");
    WriteTextFile(dir / "prob_map.yaml", "{0: floor, 1: blue_object, 2: blue_object, 3: ignore}\n");
  }
  fs::path method_file() const { return dir / "method.yaml"; }
  SegmentationSourceOptions Read(const std::string& yaml, YAML::Node* resolved = nullptr) const {
    YAML::Node r;
    return ReadSegmentationSource(YAML::Load(yaml), {method_file(), "methods[cnn]."}, kClasses,
                                  resolved ? resolved : &r);
  }
};

std::vector<float> Probabilities(int width, int height, const std::vector<float>& pixel) {
  std::vector<float> values;
  for (int i = 0; i < width * height; ++i) values.insert(values.end(), pixel.begin(), pixel.end());
  return values;
}

// Label images named by rgb stem → sequence on disk → pixel-surfel map: the map carries the
// file's classes (not the sequence's own labels), and `ignore` pixels give no measurement.
TEST(SegmentationFiles, LabelImagesRoundTripIntoTheFusedMap) {
  Fixture fx;
  SequenceMetadata metadata;
  metadata.camera = Camera();
  metadata.classes = kClasses;
  {
    SequenceWriter writer(fx.dir / "seq", metadata);
    for (std::size_t i = 0; i < 3; ++i) writer.Write(PlaneFrame(i));
    writer.Commit();
  }
  // 8-bit for the first frame, 16-bit for the others: both are label PNGs.
  cv::imwrite((fx.dir / "cnn" / "000000.png").string(), CnnLabels(CV_8UC1));
  WriteLabelPng(fx.dir / "cnn" / "000001.png", CnnLabels());
  WriteLabelPng(fx.dir / "cnn" / "000002.png", CnnLabels());

  YAML::Node resolved;
  const SegmentationSourceOptions options =
      fx.Read("{source: files, folder: cnn, kind: labels, class_map: labels_map.yaml}", &resolved);
  EXPECT_EQ(resolved["folder"].as<std::string>(), (fx.dir / "cnn").lexically_normal().string());
  EXPECT_EQ(resolved["class_map"].as<std::string>(), (fx.dir / "labels_map.yaml").string());
  EXPECT_EQ(resolved["source"].as<std::string>(), "files");

  auto reader = OpenSequence(fx.dir / "seq");
  PixelSurfelMapper mapper(reader->info().camera, reader->info().classes, PixelSurfelMapperOptions{});
  MapSequenceOptions map_options;
  map_options.show_progress = false;
  map_options.prepare_frame = [&](Frame* f) { return ApplySegmentationSource(options, f); };
  const MapSequenceResult result = MapSequence(*reader, mapper, map_options);
  ASSERT_EQ(result.frames.size(), 3u);
  ASSERT_TRUE(result.problems.empty()) << result.problems.front();

  std::size_t floor = 0, blue = 0, unlabelled = 0;
  for (const MapElement& e : mapper.ExportCloud().elements) {
    const float u = 30.0f * e.p_W.x() / e.p_W.z() + 15.5f;  // the block's centre pixel
    if (u < 12.0f) {
      EXPECT_EQ(e.label, 10) << "u " << u;
      ++floor;
    } else if (u < 16.0f) {
      EXPECT_EQ(e.label, kUnknownClassId) << "ignored pixels give no measurement, u " << u;
      ++unlabelled;
    } else {
      EXPECT_EQ(e.label, 13) << "u " << u;
      ++blue;
    }
  }
  EXPECT_EQ(floor, 3u * 6u);
  EXPECT_EQ(unlabelled, 6u);
  EXPECT_EQ(blue, 4u * 6u);
}

TEST(SegmentationFiles, FilesAreMatchedByRgbStemOrByZeroPaddedIndex) {
  Fixture fx;
  const Frame frame = PlaneFrame(3, "/data/rgbd_dataset_freiburg1_xyz/rgb/1305031102.175304.png");
  const auto by_stem = fx.Read("{source: files, folder: cnn, class_map: labels_map.yaml}");
  EXPECT_EQ(by_stem.file_source->FileFor(frame), fx.dir / "cnn" / "1305031102.175304.png");
  const auto by_index =
      fx.Read("{source: files, folder: cnn, class_map: prob_map.yaml, kind: probabilities, naming: index}");
  EXPECT_EQ(by_index.file_source->FileFor(frame), fx.dir / "cnn" / "000003.npy");
  const auto four = fx.Read("{source: files, folder: cnn, class_map: labels_map.yaml, naming: index, index_digits: 4}");
  EXPECT_EQ(four.file_source->FileFor(frame), fx.dir / "cnn" / "0003.png");
  // Without an rgb file name only the index can match.
  ExpectInputError([&] { by_stem.file_source->FileFor(PlaneFrame(5)); },
                   {"frame 5", "no rgb file name", "naming: index"});
}

TEST(SegmentationFiles, ProbabilityChannelsMappedToOneClassAreSummedAndIgnoredOnesDropped) {
  Fixture fx;
  // Channels: floor 0.2, blue 0.3 + 0.1, ignore 0.4 → p(class | not ignored) = (1/3, 2/3, 0).
  std::vector<float> values = Probabilities(kWidth, kHeight, {0.2f, 0.3f, 0.1f, 0.4f});
  const std::size_t all_ignored = (std::size_t(5) * kWidth + 7) * 4;  // pixel (u=7, v=5)
  values[all_ignored + 0] = values[all_ignored + 1] = values[all_ignored + 2] = 0.0f;
  values[all_ignored + 3] = 1.0f;
  WriteNpy(fx.dir / "cnn" / "f32.npy", {kHeight, kWidth, 4}, values);
  WriteNpy(fx.dir / "cnn" / "f64.npy", {kHeight, kWidth, 4},
           std::vector<double>(values.begin(), values.end()));
  const auto options =
      fx.Read("{source: files, folder: cnn, kind: probabilities, class_map: prob_map.yaml}");
  for (const char* stem : {"f32", "f64"}) {
    SCOPED_TRACE(stem);
    Frame f = PlaneFrame(0, std::string("rgb/") + stem + ".png");
    ASSERT_TRUE(ApplySegmentationSource(options, &f).ok());
    EXPECT_TRUE(f.labels.empty()) << "probabilities replace the sequence's labels";
    ASSERT_EQ(f.probabilities.type(), CV_32FC3);  // one channel per class, class-list order
    const float* p = f.probabilities.ptr<float>(2) + 3 * 9;
    EXPECT_NEAR(p[0], 1.0f / 3.0f, 1e-6f);
    EXPECT_NEAR(p[1], 2.0f / 3.0f, 1e-6f);
    EXPECT_EQ(p[2], 0.0f);
    const float* q = f.probabilities.ptr<float>(5) + 3 * 7;
    EXPECT_NEAR(q[0], 1.0f / 3.0f, 1e-6f) << "a fully ignored pixel is uninformative";
    EXPECT_NEAR(q[1], 1.0f / 3.0f, 1e-6f);
    EXPECT_NEAR(q[2], 1.0f / 3.0f, 1e-6f);
  }

  // Into a map: every surfel measured with p(blue) = 2/3 ends blue.
  PixelSurfelMapperOptions po;
  po.surfel.semantics.model = FusionModel::kMulticlassLogOdds;
  PixelSurfelMapper mapper(Camera(), kClasses, po);
  for (std::size_t i = 0; i < 3; ++i) {
    Frame f = PlaneFrame(i, "rgb/f32.png");
    ASSERT_TRUE(ApplySegmentationSource(options, &f).ok());
    const IntegrateResult r = mapper.Integrate(f);
    ASSERT_TRUE(r.status.ok()) << r.status.message();
  }
  const MapCloud cloud = mapper.ExportCloud();
  ASSERT_FALSE(cloud.elements.empty());
  for (const MapElement& e : cloud.elements) EXPECT_EQ(e.label, 13);
}

TEST(SegmentationFiles, BinaryMasksInTheThesisConventionGiveTheTwoNamedClasses) {
  Fixture fx;
  cv::Mat grey(kHeight, kWidth, CV_8UC1, cv::Scalar(255));
  grey(cv::Rect(0, 0, 10, kHeight)).setTo(0);  // black = class of interest
  cv::imwrite((fx.dir / "cnn" / "000000.png").string(), grey);
  cv::Mat colour(kHeight, kWidth, CV_8UC3, cv::Scalar(250, 250, 250));
  colour(cv::Rect(20, 0, 12, kHeight)).setTo(cv::Scalar(30, 20, 10));
  cv::imwrite((fx.dir / "cnn" / "000001.png").string(), colour);
  const auto options = fx.Read(
      "{source: files, folder: cnn, kind: binary_mask, naming: index, object_class: blue_object, "
      "background_class: sand}");
  Frame a = PlaneFrame(0), b = PlaneFrame(1);
  ASSERT_TRUE(ApplySegmentationSource(options, &a).ok());
  ASSERT_TRUE(ApplySegmentationSource(options, &b).ok());
  EXPECT_EQ(a.labels.at<std::uint16_t>(3, 9), 13);
  EXPECT_EQ(a.labels.at<std::uint16_t>(3, 10), 4);
  EXPECT_EQ(b.labels.at<std::uint16_t>(3, 19), 4);
  EXPECT_EQ(b.labels.at<std::uint16_t>(3, 20), 13);
  EXPECT_EQ(a.labels_path, (fx.dir / "cnn" / "000000.png").string());
}

TEST(SegmentationFiles, UnmappedLabelIdsAreAnErrorOrIgnoredOnRequest) {
  Fixture fx;
  cv::Mat ids = CnnLabels();
  ids.at<std::uint16_t>(4, 20) = 9;  // not in the class map
  WriteLabelPng(fx.dir / "cnn" / "000002.png", ids);
  Frame f = PlaneFrame(2);
  const auto strict = fx.Read("{source: files, folder: cnn, class_map: labels_map.yaml, naming: index}");
  ExpectInputError([&] { ApplySegmentationSource(strict, &f); },
                   {"frame 2", "000002.png", "pixel (u=20, v=4) has id 9", "labels_map.yaml"});
  EXPECT_EQ(f.labels.at<std::uint16_t>(0, 0), 10) << "the frame is unchanged after an error";
  const auto lenient = fx.Read(
      "{source: files, folder: cnn, class_map: labels_map.yaml, naming: index, ignore_unmapped_ids: true}");
  ASSERT_TRUE(ApplySegmentationSource(lenient, &f).ok());
  EXPECT_EQ(f.labels.at<std::uint16_t>(4, 20), kUnknownClassId);
  EXPECT_EQ(f.labels.at<std::uint16_t>(4, 21), 13);
  EXPECT_EQ(f.labels.at<std::uint16_t>(4, 0), 10);
}

TEST(SegmentationFiles, BadFramesNameTheFrameTheFileAndThePixel) {
  Fixture fx;
  const auto labels = fx.Read("{source: files, folder: cnn, class_map: labels_map.yaml, naming: index}");
  const auto probs = fx.Read(
      "{source: files, folder: cnn, kind: probabilities, class_map: prob_map.yaml, naming: index}");
  auto apply = [](const SegmentationSourceOptions& o, std::size_t index) {
    Frame f = PlaneFrame(index);
    ApplySegmentationSource(o, &f);
  };
  const std::string dir = (fx.dir / "cnn").string();

  ExpectInputError([&] { apply(labels, 0); }, {"frame 0", dir + "/000000.png", "not found"});
  ExpectInputError([&] { apply(probs, 0); }, {"frame 0", "000000.npy", "not found"});

  WriteLabelPng(fx.dir / "cnn" / "000001.png", cv::Mat(10, 12, CV_16UC1, cv::Scalar(0)));
  ExpectInputError([&] { apply(labels, 1); }, {"frame 1", "000001.png", "is 12x10", "32x24"});
  cv::imwrite((fx.dir / "cnn" / "000002.png").string(), cv::Mat(kHeight, kWidth, CV_8UC3));
  ExpectInputError([&] { apply(labels, 2); }, {"frame 2", "000002.png", "single-channel"});

  WriteNpy(fx.dir / "cnn" / "000001.npy", {10, 12, 4}, Probabilities(12, 10, {0.25f, 0.25f, 0.25f, 0.25f}));
  ExpectInputError([&] { apply(probs, 1); }, {"frame 1", "000001.npy", "is 12x10"});
  WriteNpy(fx.dir / "cnn" / "000002.npy", {kHeight, kWidth, 3}, Probabilities(kWidth, kHeight, {0.5f, 0.25f, 0.25f}));
  ExpectInputError([&] { apply(probs, 2); }, {"frame 2", "000002.npy", "has 3 channels", "names 4"});
  WriteNpy(fx.dir / "cnn" / "000003.npy", {kHeight * kWidth * 4}, Probabilities(kWidth, kHeight, {0.25f, 0.25f, 0.25f, 0.25f}));
  ExpectInputError([&] { apply(probs, 3); }, {"frame 3", "000003.npy", "(3072,)", "(height, width, channels)"});

  std::vector<float> bad_sum = Probabilities(kWidth, kHeight, {0.25f, 0.25f, 0.25f, 0.25f});
  bad_sum[(std::size_t(1) * kWidth + 2) * 4 + 3] = 0.2f;  // pixel (u=2, v=1) sums to 0.95
  bad_sum[(std::size_t(3) * kWidth + 0) * 4 + 3] = 0.0f;  // a later bad pixel is not reported
  WriteNpy(fx.dir / "cnn" / "000004.npy", {kHeight, kWidth, 4}, bad_sum);
  ExpectInputError([&] { apply(probs, 4); }, {"frame 4", "000004.npy", "pixel (u=2, v=1)", "sum to 0.95"});
  std::vector<float> nearly = Probabilities(kWidth, kHeight, {0.25f, 0.25f, 0.25f, 0.2505f});
  WriteNpy(fx.dir / "cnn" / "000005.npy", {kHeight, kWidth, 4}, nearly);
  EXPECT_NO_THROW(apply(probs, 5)) << "5e-4 off is within the 1e-3 tolerance";

  std::vector<float> nan = Probabilities(kWidth, kHeight, {0.25f, 0.25f, 0.25f, 0.25f});
  nan[(std::size_t(2) * kWidth + 5) * 4 + 1] = std::numeric_limits<float>::quiet_NaN();
  WriteNpy(fx.dir / "cnn" / "000006.npy", {kHeight, kWidth, 4}, nan);
  ExpectInputError([&] { apply(probs, 6); }, {"frame 6", "000006.npy", "pixel (u=5, v=2) channel 1 is nan"});
  std::vector<float> negative = Probabilities(kWidth, kHeight, {0.5f, 0.5f, 0.5f, -0.5f});
  WriteNpy(fx.dir / "cnn" / "000007.npy", {kHeight, kWidth, 4}, negative);
  ExpectInputError([&] { apply(probs, 7); }, {"frame 7", "pixel (u=0, v=0) channel 3", "outside [0, 1]"});

  WriteTextFile(fx.dir / "cnn" / "000008.npy", "\x93NUMPY truncated");
  ExpectInputError([&] { apply(probs, 8); }, {"frame 8", "000008.npy"});
}

TEST(SegmentationFiles, BadClassMapsNameTheFileAndLine) {
  Fixture fx;
  const std::string block = "{source: files, folder: cnn, class_map: map.yaml}";
  auto with_map = [&](const std::string& text) {
    WriteTextFile(fx.dir / "map.yaml", text);
    return [&fx, block] { fx.Read(block); };
  };
  const std::string map = (fx.dir / "map.yaml").string();
  ExpectInputError(with_map("0: floor\n1: coral\n"),
                   {map + ":2", "'coral'", "not a class", "floor, blue_object, sand", "ignore"});
  ExpectInputError(with_map("0: floor\n1: [sand\n"), {map + ":", "malformed YAML"});
  ExpectInputError(with_map("0: floor\nrock: sand\n"), {map + ":2", "id 'rock'", "0..65535"});
  ExpectInputError(with_map("0: floor\n70000: sand\n"), {map + ":2", "'70000'"});
  // The same key twice is a YAML error; the same id written twice differently is the map's.
  ExpectInputError(with_map("0: floor\n0: sand\n"), {map + ":2", "duplicate key '0'"});
  ExpectInputError(with_map("0: floor\n00: sand\n"), {map + ":2", "id 00 is mapped twice"});
  ExpectInputError(with_map("0: {name: floor}\n"), {map + ":1", "class name or ignore"});
  ExpectInputError(with_map("[floor, sand]\n"), {map, "non-empty mapping"});
  fs::remove(fx.dir / "map.yaml");
  ExpectInputError([&] { fx.Read(block); }, {"method.yaml", "segmentation", map, "class map not found"});
  // Probability channels must be numbered 0..C−1.
  WriteTextFile(fx.dir / "map.yaml", "0: floor\n2: sand\n");
  ExpectInputError([&] { fx.Read("{source: files, folder: cnn, class_map: map.yaml, kind: probabilities}"); },
                   {map, "channel 1 is missing"});
}

TEST(SegmentationFiles, BadBlocksNameTheKey) {
  Fixture fx;
  ExpectInputError([&] { fx.Read("{source: files, class_map: labels_map.yaml}"); },
                   {"method.yaml", "methods[cnn].segmentation", "needs folder"});
  ExpectInputError([&] { fx.Read("{source: files, folder: nowhere, class_map: labels_map.yaml}"); },
                   {"method.yaml:1", "methods[cnn].segmentation.folder", "nowhere is not a folder"});
  ExpectInputError([&] { fx.Read("{source: files, folder: cnn}"); }, {"kind labels needs class_map"});
  ExpectInputError([&] { fx.Read("{source: files, folder: cnn, kind: logits, class_map: labels_map.yaml}"); },
                   {"methods[cnn].segmentation.kind", "unknown segmentation file kind 'logits'"});
  ExpectInputError([&] { fx.Read("{source: files, folder: cnn, naming: stamp, class_map: labels_map.yaml}"); },
                   {"segmentation.naming", "stem or index"});
  ExpectInputError(
      [&] { fx.Read("{source: files, folder: cnn, kind: binary_mask, class_map: labels_map.yaml}"); },
      {"segmentation.class_map", "not a class map"});
  ExpectInputError([&] { fx.Read("{source: files, folder: cnn, kind: binary_mask, object_class: sand}"); },
                   {"needs object_class"});
  ExpectInputError(
      [&] { fx.Read("{source: files, folder: cnn, kind: binary_mask, object_class: coral, background_class: sand}"); },
      {"segmentation.object_class", "no class 'coral'"});
  ExpectInputError(
      [&] { fx.Read("{source: files, folder: cnn, class_map: labels_map.yaml, index_digits: 0}"); },
      {"index_digits must be in 1..12"});
  ExpectInputError([&] { fx.Read("{source: sequence, folder: cnn}"); },
                   {"segmentation.folder", "only used by source files"});
}

// In an experiment config, folder and class_map are relative to the config's folder, whatever
// the runner later passes as the options' source (the dataset).
TEST(SegmentationFiles, ExperimentConfigPathsResolveBesideTheConfig) {
  Fixture fx;
  fs::create_directories(fx.dir / "configs" / "cnn");
  fs::create_directories(fx.dir / "data" / "freiburg1_xyz");
  WriteTextFile(fx.dir / "configs" / "classes.yaml", "{0: floor, 1: sand}\n");
  WriteTextFile(fx.dir / "configs" / "exp.yaml", R"(
experiment: cnn
datasets:
  - {name: tum, sequence: ../data/freiburg1_xyz}
methods:
  - name: surfel_cnn
    mapper: surfel
    segmentation: {source: files, folder: cnn, kind: labels, class_map: classes.yaml}
seeds: [1]
)");
  const ExperimentConfig config = LoadExperimentConfig(fx.dir / "configs" / "exp.yaml", MapperNames());
  ASSERT_EQ(config.methods.size(), 1u);
  const YAML::Node block = config.methods[0].segmentation;
  EXPECT_EQ(block["folder"].as<std::string>(), (fx.dir / "configs" / "cnn").string());
  EXPECT_EQ(block["class_map"].as<std::string>(), (fx.dir / "configs" / "classes.yaml").string());
  YAML::Node resolved;
  const auto options = ReadSegmentationSource(block, {fx.dir / "data" / "freiburg1_xyz", "methods[0]."},
                                              kClasses, &resolved);
  ASSERT_NE(options.file_source, nullptr);
  EXPECT_EQ(options.file_source->options().folder, (fx.dir / "configs" / "cnn").string());
}

}  // namespace
}  // namespace reefmap
