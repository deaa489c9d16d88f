// Every enum that configs, command lines and reports spell as text, through its name table: the
// names are the ones configs use (listed here independently of the tables), every name round-trips
// through EnumName / ParseEnum, and an unknown name is an error listing every valid name.

#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "reefmap/core/baselines/pixel_surfel_mapper.h"
#include "reefmap/core/baselines/voxel_mapper_options.h"
#include "reefmap/core/enum_names.h"
#include "reefmap/core/navigation/diver_detector.h"
#include "reefmap/core/navigation/diver_path.h"
#include "reefmap/core/navigation/diver_tracker.h"
#include "reefmap/core/navigation/elevation_map.h"
#include "reefmap/core/navigation/nmpc.h"
#include "reefmap/core/navigation/position_controller.h"
#include "reefmap/core/semantics/fusion_model.h"
#include "reefmap/core/surfel/surfel_fusion_options.h"
#include "reefmap/core/surfel/surfel_pruning.h"
#include "reefmap/datasets/noise/depth_noise.h"
#include "reefmap/datasets/sequence_reader.h"
#include "reefmap/eval/geometry/geometry_metrics.h"
#include "reefmap/eval/metric_types.h"
#include "reefmap/eval/semantics/class_area.h"
#include "reefmap/experiments/generate/frame_figures.h"
#include "reefmap/experiments/generate/generator_spec.h"
#include "reefmap/experiments/map_outputs.h"
#include "reefmap/experiments/options_binding.h"
#include "reefmap/experiments/segmentation_files.h"
#include "reefmap/experiments/segmentation_source.h"
#include "reefmap/experiments/simulate/mission_config.h"
#include "support/expect_error.h"

namespace reefmap {
namespace {

std::string Join(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// `expected` are the names in table order, as configs and command lines spell them.
template <typename E>
void ExpectNameTable(const std::string& what, const std::vector<std::string>& expected) {
  SCOPED_TRACE(what);
  EXPECT_EQ(EnumNames<E>::kWhat, what);
  std::vector<std::string> names;
  std::set<int> values;
  for (const EnumNameEntry<E>& entry : EnumNames<E>::kTable) {
    names.push_back(entry.name);
    EXPECT_TRUE(values.insert(static_cast<int>(entry.value)).second)
        << "two names for one value: " << entry.name;
  }
  ASSERT_EQ(names, expected);
  // The enumerators are 0..N-1: a table that lacks one, or names a value twice, breaks this.
  for (int i = 0; i < static_cast<int>(expected.size()); ++i) EXPECT_TRUE(values.count(i)) << i;
  EXPECT_STREQ(EnumName(static_cast<E>(expected.size() + 5)), "invalid");
  EXPECT_EQ(EnumNameList<E>(), Join(expected));

  const std::size_t n = expected.size();
  for (std::size_t i = 0; i < n; ++i) {
    const E value = EnumNames<E>::kTable[i].value;
    EXPECT_EQ(EnumName(value), expected[i]);
    E parsed = EnumNames<E>::kTable[(i + 1) % n].value;  // another value, so parsing must set it
    const Status s = ParseEnum(expected[i], &parsed);
    ASSERT_TRUE(s.ok()) << s.message();
    EXPECT_EQ(parsed, value) << expected[i];
  }

  // Unknown names, including near misses, fail listing every valid name and leave the value.
  const E before = EnumNames<E>::kTable[n - 1].value;
  for (const std::string& bad :
       std::vector<std::string>{"no_such_name", expected[0] + " ", "", "X" + expected[0]}) {
    E value = before;
    const Status s = ParseEnum(bad, &value);
    ASSERT_FALSE(s.ok()) << "'" << bad << "' parsed";
    EXPECT_EQ(s.message(), "unknown " + what + " '" + bad + "' (valid: " + Join(expected) + ")");
    EXPECT_EQ(value, before);
  }
}

TEST(EnumNames, CoreEnumsRoundTripAndListTheirNames) {
  ExpectNameTable<FusionModel>("fusion model",
                               {"binary_logodds", "multiclass_logodds", "bayesian", "majority"});
  ExpectNameTable<HistogramPolicy>("histogram policy", {"majority_label", "label_fraction"});
  ExpectNameTable<BayesianLikelihood>("bayesian likelihood", {"measurement", "confusion"});
  ExpectNameTable<IsmLogOdds>("ism log-odds preset", {"from_probabilities", "thesis_printed"});
  ExpectNameTable<FusionWeight>("fusion weight", {"inverse_square_depth", "unit"});
  ExpectNameTable<FreeSpacePolicy>("free-space policy", {"remove", "down_weight", "ignore"});
  ExpectNameTable<PruningRule>("pruning rule", {"rarely_seen", "contradicted"});
  ExpectNameTable<TsdfWeighting>("TSDF weighting", {"constant", "inverse_square_depth"});
  ExpectNameTable<PixelSurfelPosition>("pixel surfel position", {"centre_pixel", "valid_mean"});
  ExpectNameTable<TrackerPreset>("tracker preset", {"thesis", "tuned"});
  ExpectNameTable<ProcessNoiseModel>("process_noise", {"diagonal", "white_noise_acceleration"});
  ExpectNameTable<CentreLinePixels>("centre_line_pixels", {"all", "diver_mask"});
  ExpectNameTable<PointNoiseModel>("depth noise model", {"kinect", "stereo", "constant"});
  ExpectNameTable<NmpcJacobian>("NMPC jacobian", {"autodiff", "numeric"});
  ExpectNameTable<ThrustSign>("thrust_sign", {"equation_3_6", "horizontal_force"});
  ExpectNameTable<DiverPathKind>("diver path kind", {"sinusoid", "waypoints"});
}

TEST(EnumNames, DatasetAndEvaluationEnumsRoundTripAndListTheirNames) {
  ExpectNameTable<DepthNoiseModel>("depth noise model", {"none", "kinect", "stereo", "icl_nuim"});
  ExpectNameTable<SequenceFormat>("sequence format", {"auto", "reefmap", "tum", "icl"});
  ExpectNameTable<PoseSource>("pose source", {"groundtruth", "odometry"});
  ExpectNameTable<TrajectoryAlignment>("trajectory alignment", {"none", "se3", "sim3"});
  ExpectNameTable<RpeDeltaUnit>("RPE delta unit", {"frames", "seconds"});
  ExpectNameTable<MetricDirection>("metric direction", {"lower_is_better", "higher_is_better"});
  ExpectNameTable<TableFormat>("table format", {"md", "tex", "csv"});
  ExpectNameTable<ClassAreaMethod>("class area method", {"coverage", "element_sum"});
  ExpectNameTable<CompletenessElements>("completeness_elements", {"extent", "centres"});
  ExpectNameTable<PrecisionElements>("precision_elements", {"extent", "centres"});
}

TEST(EnumNames, ExperimentEnumsRoundTripAndListTheirNames) {
  ExpectNameTable<SegmentationSource>(
      "segmentation source", {"sequence", "ground_truth", "colour_threshold", "files", "none"});
  ExpectNameTable<SegmentationFileKind>("segmentation file kind",
                                        {"labels", "probabilities", "binary_mask"});
  ExpectNameTable<SegmentationFileNaming>("file naming", {"stem", "index"});
  ExpectNameTable<TrajectoryKind>("trajectory type",
                                  {"lawnmower", "orbit", "line", "loop", "tum_file"});
  ExpectNameTable<FramePanel>("panel", {"rgb", "superpixels", "mask", "segmented"});
  ExpectNameTable<ColourBy>("colouring", {"rgb", "label", "confidence", "entropy"});
  ExpectNameTable<MissionKind>("mission", {"diver_following", "terrain_following"});
  ExpectNameTable<SequenceView>("view", {"downward", "forward"});
}

// The completeness and precision choices spell the same names for different enumerators.
TEST(EnumNames, SharedNamesMapToEachEnumsOwnValue) {
  CompletenessElements completeness = CompletenessElements::kCentres;
  ASSERT_TRUE(ParseEnum("extent", &completeness).ok());
  EXPECT_EQ(completeness, CompletenessElements::kDiscs);
  PrecisionElements precision = PrecisionElements::kCentres;
  ASSERT_TRUE(ParseEnum("extent", &precision).ok());
  EXPECT_EQ(precision, PrecisionElements::kExtent);
}

struct WeightBlock {
  double sigma_m = 0.5;
  FusionWeight weight = FusionWeight::kInverseSquareDepth;
};
void BindWeightBlock(FieldBinder& b, WeightBlock& o) {
  b.Field("sigma_m", o.sigma_m);
  b.Enum("weight", o.weight);
}

TEST(EnumNames, YamlBinderReadsWritesAndNamesFileLineFieldAndChoices) {
  WeightBlock o;
  const YAML::Node resolved =
      ReadOptions(YAML::Load("sigma_m: 1\nweight: unit\n"), "f.yaml", "fusion.", &o, BindWeightBlock);
  EXPECT_EQ(o.weight, FusionWeight::kUnit);
  EXPECT_EQ(resolved["weight"].as<std::string>(), "unit");
  WeightBlock defaults;
  EXPECT_EQ(ReadOptions(YAML::Node(), "f.yaml", "", &defaults, BindWeightBlock)["weight"]
                .as<std::string>(),
            "inverse_square_depth");
  testing::ExpectInputError(
      [&] {
        ReadOptions(YAML::Load("sigma_m: 1\nweight: quadratic\n"), "f.yaml", "fusion.", &o,
                    BindWeightBlock);
      },
      {"f.yaml:2: fusion.weight: unknown fusion weight 'quadratic' (valid: inverse_square_depth, "
       "unit)"});
}

}  // namespace
}  // namespace reefmap
