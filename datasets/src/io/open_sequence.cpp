// Format detection and the per-format construction of frame lists.

#include <algorithm>
#include <cmath>
#include <regex>
#include <sstream>

#include "io/frame_list_reader.h"
#include "reefmap/datasets/io/image_io.h"
#include "reefmap/datasets/io/sequence_metadata.h"
#include "reefmap/datasets/io/tum_files.h"
#include "reefmap/datasets/mesh_io/ply_mesh.h"
#include "reefmap/datasets/sequence_reader.h"

namespace reefmap {
namespace fs = std::filesystem;

Status SequenceReadOptions::Validate() const {
  if (!(max_association_dt_s > 0.0)) return Status::Error("max_association_dt_s must be positive");
  if (!(pose_interpolation.max_extrapolation_s >= 0.0)) {
    return Status::Error("pose_interpolation.max_extrapolation_s must be ≥ 0");
  }
  if (!(pose_interpolation.max_gap_s > 0.0)) {
    return Status::Error("pose_interpolation.max_gap_s must be positive");
  }
  if (!(icl_raw_depth_unit_m > 0.0)) return Status::Error("icl_raw_depth_unit_m must be positive");
  if (!(icl_raw_frame_rate_hz > 0.0)) return Status::Error("icl_raw_frame_rate_hz must be positive");
  return Status::Ok();
}

namespace {

const std::regex kIclRawPng(R"(scene_(\d+)_(\d+)\.png)");

bool HasIclRawFrames(const fs::path& folder) {
  for (const auto& e : fs::directory_iterator(folder)) {
    if (std::regex_match(e.path().filename().string(), kIclRawPng)) return true;
  }
  return false;
}

std::vector<double> Stamps(const std::vector<StampedPath>& list) {
  std::vector<double> s;
  s.reserve(list.size());
  for (const auto& e : list) s.push_back(e.stamp);
  return s;
}

// Attaches the images of `extra` (labels, gt labels) to the frames whose rgb stamp they match.
void AttachByStamp(std::vector<FrameEntry>* frames, const std::vector<StampedPath>& extra,
                   const fs::path& folder, double max_dt,
                   fs::path FrameEntry::*member, const fs::path& index_file) {
  std::vector<double> frame_stamps;
  for (const auto& f : *frames) frame_stamps.push_back(f.stamp);
  const auto matches = AssociateStamps(frame_stamps, Stamps(extra), max_dt);
  for (const auto& [i, j] : matches) (*frames)[i].*member = folder / extra[j].path;
  if (matches.size() != frames->size()) {
    // A frame without its label image would silently lose its semantics: refuse instead.
    for (std::size_t i = 0, m = 0; i < frames->size(); ++i) {
      if (m < matches.size() && matches[m].first == i) {
        ++m;
        continue;
      }
      std::ostringstream msg;
      msg << index_file.string() << ": no entry within " << max_dt << " s of frame " << i
          << " (rgb stamp " << std::fixed << (*frames)[i].stamp << ")";
      throw InputError(msg.str());
    }
  }
}

// Builds frames from rgb/depth index lists associated by stamp.
std::vector<FrameEntry> AssociateRgbDepth(const fs::path& folder, const fs::path& rgb_file,
                                          const fs::path& depth_file, double max_dt,
                                          SequenceInfo* info) {
  const auto rgb = ReadTumIndex(rgb_file);
  const auto depth = ReadTumIndex(depth_file);
  const auto matches = AssociateStamps(Stamps(rgb), Stamps(depth), max_dt);
  std::vector<FrameEntry> frames;
  frames.reserve(matches.size());
  for (const auto& [i, j] : matches) {
    FrameEntry e;
    e.stamp = rgb[i].stamp;
    e.rgb = folder / rgb[i].path;
    e.depth = folder / depth[j].path;
    frames.push_back(std::move(e));
  }
  info->unmatched_rgb = rgb.size() - matches.size();
  info->unmatched_depth = depth.size() - matches.size();
  if (frames.empty()) {
    std::ostringstream msg;
    msg << folder.string() << ": no rgb/depth pairs within " << max_dt << " s (" << rgb.size()
        << " rgb, " << depth.size() << " depth entries)";
    throw InputError(msg.str());
  }
  return frames;
}

void AttachPoses(std::vector<FrameEntry>* frames, const fs::path& trajectory_file,
                 const PoseInterpolationOptions& options, bool as_ground_truth_only) {
  const PoseInterpolator interpolator(ReadTumTrajectory(trajectory_file), options);
  for (FrameEntry& f : *frames) {
    const auto pose = interpolator.At(f.stamp);
    if (as_ground_truth_only) {
      f.T_W_C_gt = pose;
      continue;
    }
    f.T_W_C = pose;
    if (!pose) {
      std::ostringstream msg;
      msg << trajectory_file.string() << ": no pose within " << options.max_extrapolation_s
          << " s of the frame's stamp (or inside a gap longer than " << options.max_gap_s << " s)";
      f.pose_problem = msg.str();
    }
  }
}

std::unique_ptr<SequenceReader> OpenReefmap(const fs::path& folder, const SequenceReadOptions& o) {
  const SequenceMetadata meta = ReadSequenceMetadata(folder / "sequence.yaml");
  SequenceInfo info;
  info.folder = folder;
  info.format = SequenceFormat::kReefmap;
  info.description = "reefmap sequence";
  info.camera = meta.camera;
  info.depth_scale = meta.depth_scale;
  info.classes = meta.classes;
  info.provenance = meta.provenance;
  if (!meta.scene_mesh.empty()) {
    info.scene_mesh = folder / meta.scene_mesh;
    if (!fs::is_regular_file(info.scene_mesh)) {
      throw InputError((folder / "sequence.yaml").string() + ": scene_mesh " +
                       info.scene_mesh.string() + " not found");
    }
    CheckPlyMeshFile(info.scene_mesh);  // the header and the size: a damaged mesh fails now
  }

  auto frames = AssociateRgbDepth(folder, folder / "rgb.txt", folder / "depth.txt",
                                  o.max_association_dt_s, &info);
  if (fs::exists(folder / "labels.txt")) {
    AttachByStamp(&frames, ReadTumIndex(folder / "labels.txt"), folder, o.max_association_dt_s,
                  &FrameEntry::labels, folder / "labels.txt");
    info.has_labels = true;
  }
  if (fs::exists(folder / "gt_labels.txt")) {
    AttachByStamp(&frames, ReadTumIndex(folder / "gt_labels.txt"), folder,
                  o.max_association_dt_s, &FrameEntry::gt_labels, folder / "gt_labels.txt");
    info.has_gt_labels = true;
  }
  const fs::path gt = folder / "groundtruth.txt";
  const fs::path odom = folder / "odometry.txt";
  if (fs::exists(gt)) info.ground_truth_file = gt;
  if (o.pose_source == PoseSource::kOdometry) {
    if (!fs::exists(odom)) {
      throw InputError(odom.string() + ": pose source 'odometry' needs this file");
    }
    AttachPoses(&frames, odom, o.pose_interpolation, false);
    if (fs::exists(gt)) AttachPoses(&frames, gt, o.pose_interpolation, true);
    info.has_trajectory = true;
  } else if (fs::exists(gt)) {
    AttachPoses(&frames, gt, o.pose_interpolation, false);
    info.has_trajectory = true;
  }
  return std::make_unique<FrameListReader>(std::move(info), std::move(frames),
                                           DepthEncoding::kPng16, 1.0);
}

// TUM names sequences rgbd_dataset_freiburg<N>_…; each sensor has its own intrinsics.
std::string TumPresetForFolder(const fs::path& folder) {
  fs::path normal = fs::absolute(folder).lexically_normal();
  if (normal.filename().empty()) normal = normal.parent_path();  // "…/seq/" → "…/seq"
  const std::string name = normal.filename().string();
  for (const char* n : {"1", "2", "3"}) {
    if (name.find(std::string("freiburg") + n) != std::string::npos ||
        name.find(std::string("fr") + n) != std::string::npos) {
      return std::string("tum_fr") + n;
    }
  }
  return "tum_ros_default";
}

std::unique_ptr<SequenceReader> OpenTum(const fs::path& folder, const SequenceReadOptions& o) {
  SequenceInfo info;
  info.folder = folder;
  info.format = SequenceFormat::kTum;
  const CameraPreset preset =
      LoadCameraPreset(o.camera_preset.empty() ? TumPresetForFolder(folder) : o.camera_preset);
  info.description = "TUM RGB-D (camera preset " + preset.name + ")";
  info.camera = preset.camera;
  info.depth_scale = preset.depth_scale;
  auto frames = AssociateRgbDepth(folder, folder / "rgb.txt", folder / "depth.txt",
                                  o.max_association_dt_s, &info);
  if (fs::exists(folder / "groundtruth.txt")) {
    AttachPoses(&frames, folder / "groundtruth.txt", o.pose_interpolation, false);
    info.has_trajectory = true;
    info.ground_truth_file = folder / "groundtruth.txt";
  }
  return std::make_unique<FrameListReader>(std::move(info), std::move(frames),
                                           DepthEncoding::kPng16, 1.0);
}

fs::path FindIclGroundTruth(const fs::path& folder) {
  std::vector<fs::path> candidates;
  for (const auto& e : fs::directory_iterator(folder)) {
    const std::string name = e.path().filename().string();
    if (name == "groundtruth.txt" ||
        (name.size() > 9 && name.compare(name.size() - 9, 9, ".freiburg") == 0)) {
      candidates.push_back(e.path());
    }
  }
  std::sort(candidates.begin(), candidates.end());
  return candidates.empty() ? fs::path() : candidates.front();
}

std::unique_ptr<SequenceReader> OpenIclTum(const fs::path& folder, const SequenceReadOptions& o) {
  SequenceInfo info;
  info.folder = folder;
  info.format = SequenceFormat::kIcl;
  const CameraPreset preset =
      LoadCameraPreset(o.camera_preset.empty() ? "icl_nuim" : o.camera_preset);
  info.description = "ICL-NUIM, TUM-compatible layout (camera preset " + preset.name + ")";
  info.camera = preset.camera;
  info.depth_scale = preset.depth_scale;

  // associations.txt: `depth_stamp depth_path rgb_stamp rgb_path`.
  const fs::path assoc = folder / "associations.txt";
  std::vector<int> lines;
  const auto rows = ReadColumns(assoc, 4, &lines);
  std::vector<FrameEntry> frames;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    FrameEntry e;
    const double depth_stamp = ParseNumber(rows[i][0], assoc, lines[i], "depth stamp");
    e.stamp = ParseNumber(rows[i][2], assoc, lines[i], "rgb stamp");
    if (std::abs(depth_stamp - e.stamp) > o.max_association_dt_s) {
      throw InputError(assoc.string() + ":" + std::to_string(lines[i]) +
                       ": depth and rgb stamps differ by more than max_association_dt_s");
    }
    if (!frames.empty() && e.stamp <= frames.back().stamp) {
      throw InputError(assoc.string() + ":" + std::to_string(lines[i]) + ": stamp " + rows[i][2] +
                       " does not increase (line " + std::to_string(lines[i - 1]) + ")");
    }
    e.depth = folder / rows[i][1];
    e.rgb = folder / rows[i][3];
    frames.push_back(std::move(e));
  }
  if (frames.empty()) throw InputError(assoc.string() + ": no frames listed");
  const fs::path gt = FindIclGroundTruth(folder);
  if (!gt.empty()) {
    AttachPoses(&frames, gt, o.pose_interpolation, false);
    info.has_trajectory = true;
    info.ground_truth_file = gt;
  }
  return std::make_unique<FrameListReader>(std::move(info), std::move(frames),
                                           DepthEncoding::kPng16, 1.0);
}

std::unique_ptr<SequenceReader> OpenIclRaw(const fs::path& folder, const SequenceReadOptions& o) {
  SequenceInfo info;
  info.folder = folder;
  info.format = SequenceFormat::kIcl;
  const CameraPreset preset =
      LoadCameraPreset(o.camera_preset.empty() ? "icl_nuim" : o.camera_preset);
  info.description = "ICL-NUIM, raw POV-Ray layout (camera preset " + preset.name + ")";
  info.camera = preset.camera;
  info.depth_scale = preset.depth_scale;
  info.has_trajectory = true;

  std::vector<std::pair<long, fs::path>> pngs;
  for (const auto& e : fs::directory_iterator(folder)) {
    std::smatch m;
    const std::string name = e.path().filename().string();
    if (std::regex_match(name, m, kIclRawPng)) pngs.emplace_back(std::stol(m[2].str()), e.path());
  }
  std::sort(pngs.begin(), pngs.end());
  std::vector<FrameEntry> frames;
  for (std::size_t i = 0; i < pngs.size(); ++i) {
    if (i > 0 && pngs[i].first == pngs[i - 1].first) {
      throw InputError(pngs[i].second.string() + ": duplicate frame number " +
                       std::to_string(pngs[i].first) + " (also " + pngs[i - 1].second.string() + ")");
    }
    FrameEntry e;
    e.stamp = static_cast<double>(pngs[i].first) / o.icl_raw_frame_rate_hz;
    e.rgb = pngs[i].second;
    e.depth = fs::path(pngs[i].second).replace_extension(".depth");
    e.pose_file = fs::path(pngs[i].second).replace_extension(".txt");
    frames.push_back(std::move(e));
  }
  return std::make_unique<FrameListReader>(std::move(info), std::move(frames),
                                           DepthEncoding::kIclRawRange, o.icl_raw_depth_unit_m);
}

}  // namespace

SequenceFormat DetectSequenceFormat(const fs::path& folder) {
  if (!fs::is_directory(folder)) {
    throw InputError(folder.string() + ": sequence folder not found");
  }
  if (fs::exists(folder / "sequence.yaml")) return SequenceFormat::kReefmap;
  if (fs::exists(folder / "associations.txt") || HasIclRawFrames(folder)) return SequenceFormat::kIcl;
  if (fs::exists(folder / "rgb.txt") && fs::exists(folder / "depth.txt")) return SequenceFormat::kTum;
  throw InputError(folder.string() +
                   ": not a sequence folder (found none of sequence.yaml, associations.txt, "
                   "scene_NN_NNNN.png, rgb.txt + depth.txt)");
}

std::unique_ptr<SequenceReader> OpenSequence(const fs::path& folder,
                                             const SequenceReadOptions& options) {
  options.Validate().WithContext("sequence options: ").ThrowIfError();
  if (!fs::is_directory(folder)) throw InputError(folder.string() + ": sequence folder not found");
  SequenceFormat format = options.format;
  if (format == SequenceFormat::kAuto) format = DetectSequenceFormat(folder);
  if (options.pose_source == PoseSource::kOdometry && format != SequenceFormat::kReefmap) {
    throw InputError(folder.string() + ": pose source 'odometry' needs a reefmap sequence (this is " +
                     EnumName(format) + ", which has only its ground-truth trajectory)");
  }
  switch (format) {
    case SequenceFormat::kReefmap:
      return OpenReefmap(folder, options);
    case SequenceFormat::kTum:
      return OpenTum(folder, options);
    case SequenceFormat::kIcl:
      if (fs::exists(folder / "associations.txt")) return OpenIclTum(folder, options);
      if (HasIclRawFrames(folder)) return OpenIclRaw(folder, options);
      throw InputError(folder.string() +
                       ": ICL-NUIM folder needs associations.txt or scene_NN_NNNN.png frames");
    case SequenceFormat::kAuto:
      break;
  }
  throw InputError(folder.string() + ": cannot determine the sequence format");
}

}  // namespace reefmap
