#include "reefmap/experiments/segmentation_source.h"

#include "reefmap/core/semantics/semantic_options.h"
#include "reefmap/datasets/io/yaml_load.h"
#include "reefmap/experiments/config_dir.h"
#include "reefmap/experiments/options_binding.h"

namespace reefmap {

namespace fs = std::filesystem;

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
  b.Enum("source", o.source);
  b.Field("object_class", o.object_class);
  b.Field("background_class", o.background_class);
  b.Nested("colour_threshold", [&](FieldBinder& c) { Bind(c, o.colour_threshold); });
  b.Field("folder", o.files.folder);
  b.Enum("kind", o.files.kind);
  b.Field("class_map", o.files.class_map);
  b.Enum("naming", o.files.naming);
  b.Field("index_digits", o.files.index_digits);
  b.Field("ignore_unmapped_ids", o.files.ignore_unmapped_ids);
  b.Field("probability_sum_tolerance", o.files.probability_sum_tolerance);
  b.Field("black_max_value", o.files.black_max_value);
}

// `path` relative to the folder of `file`, else to the shipped configs, made absolute.
fs::path ResolveBeside(const std::string& path, const fs::path& file) {
  const fs::path p(path);
  if (p.is_absolute()) return p.lexically_normal();
  const fs::path beside = file.parent_path() / p;
  if (fs::exists(beside)) return fs::absolute(beside).lexically_normal();
  const fs::path shipped = ExperimentConfigDir() / p;
  if (fs::exists(shipped)) return fs::absolute(shipped).lexically_normal();
  return fs::absolute(beside).lexically_normal();  // reported as missing by the reader
}

// "file:line: methods[x].segmentation.key" for messages (line when the block has the key).
std::string KeyWhere(const YAML::Node& block, const OptionsSource& src, const std::string& key) {
  const bool has_key = !key.empty() && block && block.IsMap() && block[key];
  return (has_key ? YamlWhere(src.file, block[key]) : src.file.string()) + ": " + src.context +
         "segmentation" + (key.empty() ? "" : "." + key);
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

// Checks and loads the files source: paths, class map or mask classes, then the source itself.
void ReadFileSource(const YAML::Node& block, const OptionsSource& source, const ClassList& classes,
                    SegmentationSourceOptions* o) {
  SegmentationFilesOptions& f = o->files;
  if (f.folder.empty()) throw InputError(KeyWhere(block, source, "") + ": source files needs folder");
  f.folder = ResolveBeside(f.folder, source.file).string();
  if (!fs::is_directory(f.folder)) {
    throw InputError(KeyWhere(block, source, "folder") + ": " + f.folder + " is not a folder");
  }
  BinaryMaskOptions mask;
  if (f.kind == SegmentationFileKind::kBinaryMask) {
    if (!f.class_map.empty()) {
      throw InputError(KeyWhere(block, source, "class_map") +
                       ": kind binary_mask takes object_class and background_class, not a class map");
    }
    if (o->object_class.empty() || o->background_class.empty()) {
      throw InputError(KeyWhere(block, source, "kind") +
                       ": kind binary_mask needs object_class (black pixels) and background_class");
    }
    mask.object_class_id = ClassId(classes, o->object_class, source, "object_class");
    mask.background_class_id = ClassId(classes, o->background_class, source, "background_class");
  } else {
    if (f.class_map.empty()) {
      throw InputError(KeyWhere(block, source, "kind") + ": kind " + EnumName(f.kind) +
                       " needs class_map (segmenter ids → class names)");
    }
    f.class_map = ResolveBeside(f.class_map, source.file).string();
  }
  try {
    o->file_source = std::make_shared<const SegmentationFileSource>(f, classes, mask);
  } catch (const InputError& e) {
    throw InputError(KeyWhere(block, source, "") + ": " + e.what());
  }
}

}  // namespace

SegmentationSourceOptions ReadSegmentationSource(const YAML::Node& block,
                                                 const OptionsSource& source,
                                                 const ClassList& classes, YAML::Node* resolved) {
  SegmentationSourceOptions o;
  *resolved = ReadOptions(block, source.file, source.context + "segmentation.", &o,
                          [](FieldBinder& b, SegmentationSourceOptions& x) { Bind(b, x); });
  const bool makes_labels = o.source != SegmentationSource::kSequence &&
                            o.source != SegmentationSource::kNone;
  if (makes_labels && !HasSemanticClasses(classes)) {
    throw InputError(KeyWhere(block, source, "source") + ": " + EnumName(o.source) +
                     " gives labels, but the sequence has " +
                     (classes.empty() ? std::string("no classes") : std::string("only 1 class")) +
                     " and is mapped geometry only (use source sequence or none)");
  }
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
  if (o.source == SegmentationSource::kFiles) {
    ReadFileSource(block, source, classes, &o);
    (*resolved)["folder"] = o.files.folder;
    (*resolved)["class_map"] = o.files.class_map;
  } else if (!o.files.folder.empty() || !o.files.class_map.empty()) {
    throw InputError(KeyWhere(block, source, o.files.folder.empty() ? "class_map" : "folder") +
                     ": only used by source files (source is " + EnumName(o.source) + ")");
  }
  return o;
}

void ResolveSegmentationPaths(YAML::Node block, const fs::path& config_file) {
  if (!block || !block.IsMap()) return;
  for (const char* key : {"folder", "class_map"}) {
    const YAML::Node value = block[key];
    if (value && value.IsScalar() && !value.Scalar().empty()) {
      block[key] = ResolveBeside(value.Scalar(), config_file).string();
    }
  }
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
    case SegmentationSource::kFiles:
      if (!options.file_source) {
        return Status::Error(where + "segmentation source files was not loaded by ReadSegmentationSource");
      }
      options.file_source->Apply(frame);
      return Status::Ok();
    case SegmentationSource::kNone:
      frame->labels.release();
      break;
  }
  frame->probabilities.release();
  return Status::Ok();
}

}  // namespace reefmap
