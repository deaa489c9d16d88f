#pragma once
// Segmentation from files on disk: the output of any segmenter (a CNN, a labelling
// tool, the thesis' mask generator), one file per frame in one folder:
//   labels         <folder>/<name>.png   8- or 16-bit single-channel ids of the segmenter
//   probabilities  <folder>/<name>.npy   float32 or float64, shape (H, W, C), C order: what
//                                        np.save writes for an H×W×C softmax output
//   binary_mask    <folder>/<name>.png   the thesis' convention: class pixels black (§4.4)
// <name> is the frame's rgb file stem (naming: stem, e.g. rgb/1305031102.175304.png →
// 1305031102.175304) or its index zero-padded to index_digits (naming: index, e.g. 000042).
//
// A class map (YAML) translates the segmenter's ids — label values, or probability channels —
// into the experiment's class names; `ignore` means "no measurement":
//   {0: sand, 1: rock, 2: coral_branching, 255: ignore}
// Label images: an id mapped to `ignore` becomes kUnknownClassId (no measurement); an id the map
// does not name is an error unless ignore_unmapped_ids. Probability images: the class map must
// name the channels 0..C−1; channels mapped to the same class are summed, `ignore` channels are
// dropped and the rest renormalised (p(class | not ignored); a pixel whose whole mass is ignored
// becomes uniform, i.e. uninformative).
//
// Every problem with a frame's file — missing, unreadable, wrong size, wrong channel count, NaN,
// a pixel whose probabilities do not sum to 1 within probability_sum_tolerance, an unmapped id —
// is an InputError naming the frame index, the file and the first bad pixel: a folder that does
// not match the sequence fails the run rather than mapping part of it.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "reefmap/core/class_list.h"
#include "reefmap/core/frame.h"
#include "reefmap/core/segmentation/binary_mask.h"
#include "reefmap/core/enum_names.h"

namespace reefmap {

enum class SegmentationFileKind { kLabels, kProbabilities, kBinaryMask };
template <>
struct EnumNames<SegmentationFileKind> {
  static constexpr const char* kWhat = "segmentation file kind";
  static constexpr EnumNameEntry<SegmentationFileKind> kTable[] = {
      {SegmentationFileKind::kLabels, "labels"},
      {SegmentationFileKind::kProbabilities, "probabilities"},
      {SegmentationFileKind::kBinaryMask, "binary_mask"},
  };
};

enum class SegmentationFileNaming { kStem, kIndex };
template <>
struct EnumNames<SegmentationFileNaming> {
  static constexpr const char* kWhat = "file naming";
  static constexpr EnumNameEntry<SegmentationFileNaming> kTable[] = {
      {SegmentationFileNaming::kStem, "stem"},
      {SegmentationFileNaming::kIndex, "index"},
  };
};

struct SegmentationFilesOptions {
  std::string folder;     // the segmenter's output folder (absolute once read from a config)
  SegmentationFileKind kind = SegmentationFileKind::kLabels;
  std::string class_map;  // class map YAML (labels, probabilities; not for binary_mask)
  SegmentationFileNaming naming = SegmentationFileNaming::kStem;
  int index_digits = 6;               // naming: index — zero-padded width, 1..12
  bool ignore_unmapped_ids = false;   // labels: ids the class map does not name → no measurement
  float probability_sum_tolerance = 1e-3f;  // largest |Σ_c p_c − 1| accepted per pixel
  int black_max_value = 127;          // binary_mask: brightest channel ≤ this is "black"
};

// The segmenter's ids → positions in the experiment's class list.
class SegmentationClassMap {
 public:
  static constexpr std::int32_t kIgnore = -1;
  static constexpr std::int32_t kUnmapped = -2;

  // Reads `file`; errors name the file and line: missing file, malformed YAML, not a mapping,
  // an id that is not an integer in 0..65535, a repeated id, a class not in `classes`.
  static SegmentationClassMap Load(const std::filesystem::path& file, const ClassList& classes);

  const std::filesystem::path& file() const { return file_; }
  // Class index of `id`, kIgnore or kUnmapped.
  std::int32_t IndexOf(std::uint32_t id) const {
    return id < index_of_id_.size() ? index_of_id_[id] : kUnmapped;
  }
  std::size_t num_ids() const { return num_ids_; }  // ids the file names, `ignore` included
  // The smallest id in 0..num_ids()−1 the file does not name (probability channels must be
  // numbered densely), or nullopt.
  std::optional<std::uint32_t> FirstMissingChannel() const;

 private:
  std::filesystem::path file_;
  std::vector<std::int32_t> index_of_id_;  // up to the largest named id
  std::size_t num_ids_ = 0;
};

class SegmentationFileSource {
 public:
  // `options` with resolved paths; `classes` is the experiment's class list; `mask` gives the
  // class ids of black and other pixels for binary_mask (its black_max_value is replaced by the
  // options'). Throws InputError for a missing folder, a bad class map or a class map whose
  // channels are not 0..C−1 (probabilities).
  SegmentationFileSource(const SegmentationFilesOptions& options, const ClassList& classes,
                         const BinaryMaskOptions& mask = {});

  // The file that holds `frame`'s segmentation; throws when naming: stem and the frame has no
  // rgb file name.
  std::filesystem::path FileFor(const Frame& frame) const;

  // Reads the frame's file: labels and binary masks replace frame->labels (probabilities are
  // dropped); probabilities replace frame->probabilities in class-list order (labels are
  // dropped). Throws InputError naming frame and file; `frame` is unchanged then.
  void Apply(Frame* frame) const;

  const SegmentationFilesOptions& options() const { return options_; }

 private:
  cv::Mat ReadLabels(const Frame& frame, const std::filesystem::path& file) const;
  cv::Mat ReadProbabilities(const Frame& frame, const std::filesystem::path& file) const;
  cv::Mat ReadBinaryMask(const Frame& frame, const std::filesystem::path& file) const;

  SegmentationFilesOptions options_;
  ClassList classes_;
  BinaryMaskOptions mask_;
  std::optional<SegmentationClassMap> class_map_;
  std::vector<std::uint16_t> class_id_of_label_;  // labels: output id per input id (65536)
  std::vector<std::uint8_t> label_is_mapped_;     // labels: 0 = unmapped input id
};

}  // namespace reefmap
