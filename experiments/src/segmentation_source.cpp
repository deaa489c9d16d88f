#include "reefmap/experiments/segmentation_source.h"

#include "reefmap/experiments/options_binding.h"

namespace reefmap {

SegmentationSource ParseSegmentationSource(const std::string& name) {
  if (name == "sequence") return SegmentationSource::kSequence;
  if (name == "ground_truth") return SegmentationSource::kGroundTruth;
  if (name == "colour_threshold") return SegmentationSource::kColourThreshold;
  if (name == "none") return SegmentationSource::kNone;
  throw InputError("unknown segmentation source '" + name +
                   "' (expected sequence, ground_truth, colour_threshold or none)");
}

std::string ToString(SegmentationSource source) {
  switch (source) {
    case SegmentationSource::kSequence: return "sequence";
    case SegmentationSource::kGroundTruth: return "ground_truth";
    case SegmentationSource::kColourThreshold: return "colour_threshold";
    case SegmentationSource::kNone: return "none";
  }
  return "?";
}

namespace {

void Bind(FieldBinder& b, ColourThresholdOptions& o) {
  b.Field("hue_min_deg", o.hue_min_deg);
  b.Field("hue_max_deg", o.hue_max_deg);
  b.Field("saturation_min", o.saturation_min);
  b.Field("saturation_max", o.saturation_max);
  b.Field("value_min", o.value_min);
  b.Field("value_max", o.value_max);
}

void Bind(FieldBinder& b, SegmentationSourceOptions& o) {
  b.Enum("source", o.source, [](SegmentationSource s) { return ToString(s); },
         ParseSegmentationSource);
  b.Field("object_class", o.object_class);
  b.Field("background_class", o.background_class);
  b.Nested("colour_threshold", [&](FieldBinder& c) { Bind(c, o.colour_threshold); });
}

std::uint16_t ClassId(const ClassList& classes, const std::string& name, const OptionsSource& src,
                      const char* field) {
  const auto index = classes.IndexOfName(name);
  if (!index) {
    std::string known;
    for (const ClassInfo& c : classes.classes()) known += (known.empty() ? "" : ", ") + c.name;
    throw InputError(src.file.string() + ": " + src.context + "segmentation." + field + ": no class '" +
                     name + "' in the sequence (" + known + ")");
  }
  return classes[*index].id;
}

}  // namespace

SegmentationSourceOptions ReadSegmentationSource(const YAML::Node& block,
                                                 const OptionsSource& source,
                                                 const ClassList& classes, YAML::Node* resolved) {
  SegmentationSourceOptions o;
  *resolved = ReadOptions(block, source.file, source.context + "segmentation.", &o,
                          [](FieldBinder& b, SegmentationSourceOptions& x) { Bind(b, x); });
  if (o.source == SegmentationSource::kColourThreshold) {
    if (o.object_class.empty() || o.background_class.empty()) {
      throw InputError(source.file.string() + ": " + source.context +
                       "segmentation: colour_threshold needs object_class and background_class");
    }
    o.colour_threshold.object_class_id = ClassId(classes, o.object_class, source, "object_class");
    o.colour_threshold.background_class_id =
        ClassId(classes, o.background_class, source, "background_class");
    o.colour_threshold.Validate()
        .WithContext(source.file.string() + ": " + source.context + "segmentation.colour_threshold.")
        .ThrowIfError();
  }
  return o;
}

Status ApplySegmentationSource(const SegmentationSourceOptions& options, Frame* frame) {
  const std::string where = "frame " + std::to_string(frame->index) + ": ";
  switch (options.source) {
    case SegmentationSource::kSequence:
      return Status::Ok();
    case SegmentationSource::kGroundTruth:
      if (frame->gt_labels.empty()) {
        return Status::Error(where + "segmentation source ground_truth needs gt_labels");
      }
      frame->labels = frame->gt_labels.clone();
      break;
    case SegmentationSource::kColourThreshold: {
      cv::Mat labels;
      const Status s = SegmentByColourThreshold(frame->rgb, options.colour_threshold, frame->index, &labels);
      if (!s.ok()) return s;
      frame->labels = labels;
      break;
    }
    case SegmentationSource::kNone:
      frame->labels.release();
      break;
  }
  frame->probabilities.release();
  return Status::Ok();
}

}  // namespace reefmap
