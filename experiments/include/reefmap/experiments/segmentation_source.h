#pragma once
// Where the labels a mapper receives come from:
//   sequence          the sequence's labels/ (e.g. the generator's noisy segmentation, or any
//                     CNN's output written as label images)        — default
//   ground_truth      the sequence's gt_labels/ (an oracle segmenter)
//   colour_threshold  HSV thresholds on the RGB image, as in the thesis' experiment (§4.5):
//                     object_class for pixels inside, background_class for the rest
//   files             one file per frame from any segmenter: label images, per-class
//                     probability images (.npy) or binary masks (segmentation_files.h)
//   none              no labels: geometry only
// YAML (methods[].segmentation):
//   {source: colour_threshold, object_class: blue_object, background_class: floor,
//    colour_threshold: {hue_min_deg: 200, hue_max_deg: 260, saturation_min: 0.4, value_min: 0.15}}
//   {source: files, folder: cnn_output, kind: labels, class_map: cnn_classes.yaml}
//   {source: files, folder: cnn_output, kind: probabilities, class_map: cnn_classes.yaml}
//   {source: files, folder: masks, kind: binary_mask, object_class: blue_object,
//    background_class: floor}
// with naming: stem|index, index_digits, ignore_unmapped_ids, probability_sum_tolerance and
// black_max_value as in SegmentationFilesOptions.

#include <filesystem>
#include <memory>
#include <string>

#include <yaml-cpp/yaml.h>

#include "reefmap/core/frame.h"
#include "reefmap/core/segmentation/colour_threshold.h"
#include "reefmap/experiments/mapper_registry.h"
#include "reefmap/experiments/segmentation_files.h"
#include "reefmap/core/enum_names.h"

namespace reefmap {

enum class SegmentationSource { kSequence, kGroundTruth, kColourThreshold, kFiles, kNone };
template <>
struct EnumNames<SegmentationSource> {
  static constexpr const char* kWhat = "segmentation source";
  static constexpr EnumNameEntry<SegmentationSource> kTable[] = {
      {SegmentationSource::kSequence, "sequence"},
      {SegmentationSource::kGroundTruth, "ground_truth"},
      {SegmentationSource::kColourThreshold, "colour_threshold"},
      {SegmentationSource::kFiles, "files"},
      {SegmentationSource::kNone, "none"},
  };
};

struct SegmentationSourceOptions {
  SegmentationSource source = SegmentationSource::kSequence;
  ColourThresholdOptions colour_threshold;  // class ids filled from the two names below
  std::string object_class;      // colour_threshold: class of pixels inside; binary_mask: black
  std::string background_class;  // colour_threshold: class of the other pixels; binary_mask: white
  SegmentationFilesOptions files;  // files: folder, kind, class map, naming, …
  std::shared_ptr<const SegmentationFileSource> file_source;  // files: loaded by the reader
};

// Reads the block (null = defaults) and resolves class names against `classes`; errors name
// the file, key and line. A sequence with fewer than two classes is mapped geometry only
// (HasSemanticClasses): every source but sequence and none is then an error. `resolved` receives every field. For source files, relative folder
// and class_map paths resolve against the folder of source.file (see ResolveSegmentationPaths
// for experiment configs), and the class map is loaded here, so its errors come before mapping.
SegmentationSourceOptions ReadSegmentationSource(const YAML::Node& block,
                                                 const OptionsSource& source,
                                                 const ClassList& classes, YAML::Node* resolved);

// Makes the `folder` and `class_map` of a segmentation block absolute: a relative path
// resolves beside `config_file`, else in the shipped experiments/configs/ if it exists there
// (as datasets' paths do). Experiment configs call it for every expanded method.
void ResolveSegmentationPaths(YAML::Node block, const std::filesystem::path& config_file);

// Replaces frame->labels according to the source (probabilities are dropped for every source
// but `sequence`, and replace the labels for files of kind probabilities). An error names the
// frame. Source files throws InputError instead (naming frame and file) when the frame's file
// is missing or malformed: an output folder that does not match the sequence is a
// configuration error, not a bad frame.
Status ApplySegmentationSource(const SegmentationSourceOptions& options, Frame* frame);

}  // namespace reefmap
