#include "reefmap/experiments/segmentation_files.h"

#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "reefmap/datasets/io/image_io.h"
#include "reefmap/datasets/io/yaml_load.h"
#include "reefmap/datasets/io/npy_io.h"

namespace reefmap {

namespace fs = std::filesystem;

namespace {

std::string KnownClasses(const ClassList& classes) {
  std::string known;
  for (const ClassInfo& c : classes.classes()) known += (known.empty() ? "" : ", ") + c.name;
  return known.empty() ? "the sequence has no classes" : known;
}

std::string FramePrefix(const Frame& frame, const fs::path& file) {
  return "frame " + std::to_string(frame.index) + ": " + file.string() + ": ";
}

// Reads with `read`, adding the frame to the reader's message (which names the file).
template <typename Read>
auto ForFrame(const Frame& frame, Read read) {
  try {
    return read();
  } catch (const InputError& e) {
    throw InputError("frame " + std::to_string(frame.index) + ": " + e.what());
  }
}

void CheckSize(const Frame& frame, const fs::path& file, const char* what, int width, int height) {
  if (width != frame.width() || height != frame.height()) {
    throw InputError(FramePrefix(frame, file) + what + " is " + std::to_string(width) + "x" +
                     std::to_string(height) + ", the frame is " + std::to_string(frame.width()) +
                     "x" + std::to_string(frame.height()));
  }
}

}  // namespace

SegmentationClassMap SegmentationClassMap::Load(const fs::path& file, const ClassList& classes) {
  if (!fs::is_regular_file(file)) throw InputError(file.string() + ": class map not found");
  const YAML::Node root = LoadYamlFileStrict(file);
  if (!root.IsMap() || root.size() == 0) {
    throw InputError(file.string() + ": a class map is a non-empty mapping of segmenter ids to "
                     "class names, e.g. {0: sand, 1: rock, 255: ignore}");
  }
  SegmentationClassMap map;
  map.file_ = file;
  std::set<std::uint32_t> seen;
  for (const auto& kv : root) {
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "";
    std::uint32_t id = 0;
    bool ok = !key.empty() && key.size() <= 5;
    for (char c : key) ok = ok && c >= '0' && c <= '9';
    if (ok) id = static_cast<std::uint32_t>(std::stoul(key));
    if (!ok || id > 0xFFFF) {
      throw InputError(YamlWhere(file, kv.first) + ": id '" + key +
                       "' is not an integer in 0..65535 (a label value or channel number)");
    }
    if (!seen.insert(id).second) {
      throw InputError(YamlWhere(file, kv.first) + ": id " + key + " is mapped twice");
    }
    if (!kv.second.IsScalar()) {
      throw InputError(YamlWhere(file, kv.second) + ": id " + key + " must map to a class name or ignore");
    }
    const std::string name = kv.second.Scalar();
    std::int32_t index = kIgnore;
    if (name != "ignore") {
      const auto found = classes.IndexOfName(name);
      if (!found) {
        throw InputError(YamlWhere(file, kv.second) + ": id " + key + " maps to '" + name +
                         "', which is not a class of the experiment (" + KnownClasses(classes) +
                         "; or ignore)");
      }
      index = static_cast<std::int32_t>(*found);
    }
    if (id >= map.index_of_id_.size()) map.index_of_id_.resize(std::size_t(id) + 1, kUnmapped);
    map.index_of_id_[id] = index;
  }
  map.num_ids_ = seen.size();
  return map;
}

std::optional<std::uint32_t> SegmentationClassMap::FirstMissingChannel() const {
  for (std::uint32_t c = 0; c < num_ids_; ++c) {
    if (IndexOf(c) == kUnmapped) return c;
  }
  return std::nullopt;
}

SegmentationFileSource::SegmentationFileSource(const SegmentationFilesOptions& options,
                                               const ClassList& classes,
                                               const BinaryMaskOptions& mask)
    : options_(options), classes_(classes), mask_(mask) {
  mask_.black_max_value = options.black_max_value;
  if (!fs::is_directory(options_.folder)) {
    throw InputError("segmentation folder " + options_.folder + " not found");
  }
  if (options_.index_digits < 1 || options_.index_digits > 12) {
    throw InputError("index_digits must be in 1..12, got " + std::to_string(options_.index_digits));
  }
  if (!(options_.probability_sum_tolerance >= 0.0f && options_.probability_sum_tolerance < 1.0f)) {
    throw InputError("probability_sum_tolerance must be in [0, 1), got " +
                     std::to_string(options_.probability_sum_tolerance));
  }
  if (options_.kind == SegmentationFileKind::kBinaryMask) {
    mask_.Validate().ThrowIfError();
    return;
  }
  class_map_ = SegmentationClassMap::Load(options_.class_map, classes_);
  if (options_.kind == SegmentationFileKind::kProbabilities) {
    if (classes_.empty()) {
      throw InputError(options_.class_map + ": probabilities need a sequence with classes");
    }
    if (const auto missing = class_map_->FirstMissingChannel()) {
      throw InputError(options_.class_map + ": the class map names " +
                       std::to_string(class_map_->num_ids()) +
                       " probability channels, which must be numbered 0.." +
                       std::to_string(class_map_->num_ids() - 1) + "; channel " +
                       std::to_string(*missing) + " is missing");
    }
    return;
  }
  class_id_of_label_.assign(std::size_t(kUnknownClassId) + 1, kUnknownClassId);
  label_is_mapped_.assign(std::size_t(kUnknownClassId) + 1, options_.ignore_unmapped_ids ? 1 : 0);
  for (std::uint32_t id = 0; id <= kUnknownClassId; ++id) {
    const std::int32_t index = class_map_->IndexOf(id);
    if (index == SegmentationClassMap::kUnmapped) continue;
    label_is_mapped_[id] = 1;
    if (index >= 0) class_id_of_label_[id] = classes_[std::size_t(index)].id;
  }
}

fs::path SegmentationFileSource::FileFor(const Frame& frame) const {
  const char* extension = options_.kind == SegmentationFileKind::kProbabilities ? ".npy" : ".png";
  if (options_.naming == SegmentationFileNaming::kIndex) {
    char name[32];
    std::snprintf(name, sizeof(name), "%0*zu", options_.index_digits, frame.index);
    return fs::path(options_.folder) / (std::string(name) + extension);
  }
  if (frame.rgb_path.empty()) {
    throw InputError("frame " + std::to_string(frame.index) +
                     ": no rgb file name to match the segmentation file by (use naming: index)");
  }
  return fs::path(options_.folder) / (fs::path(frame.rgb_path).stem().string() + extension);
}

void SegmentationFileSource::Apply(Frame* frame) const {
  const fs::path file = FileFor(*frame);
  if (!fs::is_regular_file(file)) {
    std::string how = options_.naming == SegmentationFileNaming::kStem
                          ? " (matched by the stem of " + frame->rgb_path + ")"
                          : " (matched by the frame index)";
    throw InputError("frame " + std::to_string(frame->index) + ": segmentation file " +
                     file.string() + " not found" + how);
  }
  switch (options_.kind) {
    case SegmentationFileKind::kLabels:
      frame->labels = ReadLabels(*frame, file);
      frame->labels_path = file.string();
      frame->probabilities.release();
      break;
    case SegmentationFileKind::kBinaryMask:
      frame->labels = ReadBinaryMask(*frame, file);
      frame->labels_path = file.string();
      frame->probabilities.release();
      break;
    case SegmentationFileKind::kProbabilities:
      frame->probabilities = ReadProbabilities(*frame, file);
      frame->labels.release();
      break;
  }
}

cv::Mat SegmentationFileSource::ReadLabels(const Frame& frame, const fs::path& file) const {
  const cv::Mat raw = ForFrame(frame, [&] { return ReadLabelPng(file); });
  CheckSize(frame, file, "label image", raw.cols, raw.rows);
  cv::Mat labels(raw.size(), CV_16UC1);
  for (int v = 0; v < raw.rows; ++v) {
    const std::uint16_t* in = raw.ptr<std::uint16_t>(v);
    std::uint16_t* out = labels.ptr<std::uint16_t>(v);
    for (int u = 0; u < raw.cols; ++u) {
      if (!label_is_mapped_[in[u]]) {
        throw InputError(FramePrefix(frame, file) + "pixel (u=" + std::to_string(u) +
                         ", v=" + std::to_string(v) + ") has id " + std::to_string(in[u]) +
                         ", which the class map " + class_map_->file().string() +
                         " does not name (map it, e.g. to ignore, or set ignore_unmapped_ids)");
      }
      out[u] = class_id_of_label_[in[u]];
    }
  }
  return labels;
}

cv::Mat SegmentationFileSource::ReadProbabilities(const Frame& frame, const fs::path& file) const {
  const NpyArray array = ForFrame(frame, [&] { return ReadNpy(file); });
  if (array.shape.size() != 3) {
    throw InputError(FramePrefix(frame, file) + "probability array has shape " +
                     array.ShapeText() + ", expected (height, width, channels)");
  }
  const std::size_t height = array.shape[0], width = array.shape[1], channels = array.shape[2];
  if (height > 1000000 || width > 1000000) {
    throw InputError(FramePrefix(frame, file) + "probability array " + array.ShapeText() +
                     " is not an image");
  }
  CheckSize(frame, file, "probability image", int(width), int(height));
  if (channels != class_map_->num_ids()) {
    throw InputError(FramePrefix(frame, file) + "probability image has " +
                     std::to_string(channels) + " channels, the class map " +
                     class_map_->file().string() + " names " +
                     std::to_string(class_map_->num_ids()));
  }
  const int k = static_cast<int>(classes_.size());
  std::vector<std::int32_t> class_of_channel(channels);
  for (std::size_t c = 0; c < channels; ++c) class_of_channel[c] = class_map_->IndexOf(std::uint32_t(c));
  const float tolerance = options_.probability_sum_tolerance;
  const float uniform = 1.0f / float(k);

  cv::Mat out(int(height), int(width), CV_32FC(k), cv::Scalar::all(0.0));
  const float* in = array.values.data();
  std::vector<float> per_class(static_cast<std::size_t>(k));
  for (int v = 0; v < int(height); ++v) {
    float* row = out.ptr<float>(v);
    for (int u = 0; u < int(width); ++u, in += channels) {
      float total = 0.0f, kept = 0.0f;
      std::fill(per_class.begin(), per_class.end(), 0.0f);
      for (std::size_t c = 0; c < channels; ++c) {
        const float p = in[c];
        if (!(p >= 0.0f && p <= 1.0f + tolerance)) {
          std::ostringstream msg;
          msg << FramePrefix(frame, file) << "pixel (u=" << u << ", v=" << v << ") channel " << c
              << " is " << p << (std::isnan(p) ? "" : ", outside [0, 1]");
          throw InputError(msg.str());
        }
        total += p;
        if (class_of_channel[c] >= 0) {
          per_class[std::size_t(class_of_channel[c])] += p;
          kept += p;
        }
      }
      if (std::abs(total - 1.0f) > tolerance) {
        std::ostringstream msg;
        msg << FramePrefix(frame, file) << "pixel (u=" << u << ", v=" << v
            << ") probabilities sum to " << total << ", not 1 (tolerance " << tolerance << ")";
        throw InputError(msg.str());
      }
      float* p_out = row + std::ptrdiff_t(u) * k;
      if (kept > 1e-6f) {
        for (int c = 0; c < k; ++c) p_out[c] = per_class[std::size_t(c)] / kept;
      } else {
        for (int c = 0; c < k; ++c) p_out[c] = uniform;
      }
    }
  }
  return out;
}

cv::Mat SegmentationFileSource::ReadBinaryMask(const Frame& frame, const fs::path& file) const {
  const cv::Mat mask = ForFrame(frame, [&] { return ReadMaskImage(file); });
  CheckSize(frame, file, "binary mask", mask.cols, mask.rows);
  cv::Mat labels;
  LabelsFromBinaryMask(mask, mask_, frame.index, &labels).ThrowIfError();
  return labels;
}

}  // namespace reefmap
