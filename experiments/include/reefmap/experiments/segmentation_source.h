#pragma once
// Where the labels a mapper receives come from (issue 5, segmentation sources):
//   sequence          the sequence's labels/ (e.g. the generator's noisy segmentation, or any
//                     CNN's output written as label images)        — default
//   ground_truth      the sequence's gt_labels/ (an oracle segmenter)
//   colour_threshold  HSV thresholds on the RGB image, as in the thesis' experiment (§4.5):
//                     object_class for pixels inside, background_class for the rest
//   none              no labels: geometry only
// YAML (methods[].segmentation):
//   {source: colour_threshold, object_class: blue_object, background_class: floor,
//    colour_threshold: {hue_min_deg: 200, hue_max_deg: 260, saturation_min: 0.4, value_min: 0.15}}

#include <string>

#include <yaml-cpp/yaml.h>

#include "reefmap/core/frame.h"
#include "reefmap/core/semantics/colour_threshold.h"
#include "reefmap/experiments/mapper_registry.h"

namespace reefmap {

enum class SegmentationSource { kSequence, kGroundTruth, kColourThreshold, kNone };
SegmentationSource ParseSegmentationSource(const std::string& name);
std::string ToString(SegmentationSource source);

struct SegmentationSourceOptions {
  SegmentationSource source = SegmentationSource::kSequence;
  ColourThresholdOptions colour_threshold;  // class ids filled from the two names below
  std::string object_class;                 // colour_threshold: class of pixels inside
  std::string background_class;             // colour_threshold: class of the other pixels
};

// Reads the block (null = defaults) and resolves class names against `classes`; errors name
// the file, key and line. `resolved` receives every field.
SegmentationSourceOptions ReadSegmentationSource(const YAML::Node& block,
                                                 const OptionsSource& source,
                                                 const ClassList& classes, YAML::Node* resolved);

// Replaces frame->labels according to the source (probabilities are dropped for every source
// but `sequence`). An error names the frame.
Status ApplySegmentationSource(const SegmentationSourceOptions& options, Frame* frame);

}  // namespace reefmap
