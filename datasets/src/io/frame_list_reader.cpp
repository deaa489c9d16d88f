#include "io/frame_list_reader.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "reefmap/datasets/io/image_io.h"
#include "reefmap/datasets/io/tum_files.h"

namespace reefmap {

FrameListReader::FrameListReader(SequenceInfo info, std::vector<FrameEntry> entries,
                                 DepthEncoding encoding, double depth_unit_m)
    : info_(std::move(info)),
      entries_(std::move(entries)),
      encoding_(encoding),
      depth_unit_m_(depth_unit_m) {
  info_.num_frames = entries_.size();
  if (!entries_.empty()) {
    info_.first_stamp = entries_.front().stamp;
    info_.last_stamp = entries_.back().stamp;
  }
  class_lookup_.assign(info_.classes.IdSpan(), -1);
  for (std::size_t i = 0; i < info_.classes.size(); ++i) {
    class_lookup_[info_.classes[i].id] = static_cast<std::int32_t>(i);
  }
}

ReadResult FrameListReader::Next() {
  ReadResult result;
  if (next_ >= entries_.size()) return result;
  const std::size_t index = next_++;
  const FrameEntry& entry = entries_[index];
  result.index = index;
  try {
    result.frame = Load(entry, index);
    result.kind = ReadResult::Kind::kFrame;
  } catch (const InputError& e) {
    result.kind = ReadResult::Kind::kBadFrame;
    std::ostringstream msg;
    msg << "frame " << index << " (stamp " << std::fixed << entry.stamp << "): " << e.what();
    result.reason = msg.str();
  }
  return result;
}

namespace {

// Every label must be a class of the sequence (or the unknown id).
void CheckLabels(const cv::Mat& labels, const std::vector<std::int32_t>& lookup,
                 const std::filesystem::path& path) {
  if (lookup.empty()) return;  // a sequence without a class list accepts any id
  for (int v = 0; v < labels.rows; ++v) {
    const std::uint16_t* row = labels.ptr<std::uint16_t>(v);
    for (int u = 0; u < labels.cols; ++u) {
      const std::uint16_t id = row[u];
      if (id == kUnknownClassId) continue;
      if (id >= lookup.size() || lookup[id] < 0) {
        throw InputError(path.string() + ": pixel (" + std::to_string(u) + ", " +
                         std::to_string(v) + ") has class id " + std::to_string(id) +
                         ", which is not in the sequence's class list");
      }
    }
  }
}

}  // namespace

Frame FrameListReader::Load(const FrameEntry& entry, std::size_t index) const {
  const PinholeCamera& cam = info_.camera;
  Frame f;
  f.index = index;
  f.stamp = entry.stamp;
  f.rgb_path = entry.rgb.string();
  f.depth_path = entry.depth.string();
  f.labels_path = entry.labels.string();

  f.rgb = ReadRgbImage(entry.rgb);
  CheckImageSize(f.rgb, cam.width, cam.height, entry.rgb);
  f.depth_m = encoding_ == DepthEncoding::kPng16
                  ? ReadDepthPng(entry.depth, info_.depth_scale)
                  : ReadIclRawDepth(entry.depth, cam, depth_unit_m_);
  CheckImageSize(f.depth_m, cam.width, cam.height, entry.depth);
  if (!entry.labels.empty()) {
    f.labels = ReadLabelPng(entry.labels);
    CheckImageSize(f.labels, cam.width, cam.height, entry.labels);
    CheckLabels(f.labels, class_lookup_, entry.labels);
  }
  if (!entry.gt_labels.empty()) {
    f.gt_labels = ReadLabelPng(entry.gt_labels);
    CheckImageSize(f.gt_labels, cam.width, cam.height, entry.gt_labels);
    CheckLabels(f.gt_labels, class_lookup_, entry.gt_labels);
  }
  if (!entry.pose_file.empty()) {
    f.T_W_C = ReadIclRawPose(entry.pose_file);
    f.has_pose = true;
  } else if (entry.T_W_C) {
    f.T_W_C = *entry.T_W_C;
    f.has_pose = true;
  } else if (!entry.pose_problem.empty()) {
    throw InputError(entry.pose_problem);
  }
  f.T_W_C_gt = entry.T_W_C_gt;
  return f;
}

SE3d ReadIclRawPose(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": pose file not found");
  std::map<std::string, Eigen::Vector3d> vectors;
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    const auto eq = line.find('=');
    const auto open = line.find('[');
    const auto close = line.find(']');
    if (eq == std::string::npos || open == std::string::npos || close == std::string::npos) {
      continue;  // scalar entries such as cam_angle
    }
    std::istringstream key_stream(line.substr(0, eq));
    std::string key;
    key_stream >> key;
    std::string numbers = line.substr(open + 1, close - open - 1);
    for (char& c : numbers) {
      if (c == ',' || c == ';') c = ' ';
    }
    std::istringstream ns(numbers);
    Eigen::Vector3d v;
    if (!(ns >> v.x() >> v.y() >> v.z()) || !v.allFinite()) {
      throw InputError(file.string() + ":" + std::to_string(line_number) + ": " + key +
                       " needs three finite numbers");
    }
    if (key == "cam_pos" && v.cwiseAbs().maxCoeff() > kMaxPositionM) {
      throw InputError(file.string() + ":" + std::to_string(line_number) +
                       ": cam_pos is beyond ±1e7 m of the origin (not a camera position)");
    }
    vectors[key] = v;
  }
  for (const char* key : {"cam_pos", "cam_dir", "cam_up"}) {
    if (vectors.count(key) == 0) throw InputError(file.string() + ": missing " + key);
  }
  const Eigen::Vector3d dir = vectors["cam_dir"];
  const Eigen::Vector3d up = vectors["cam_up"];
  if (dir.norm() < 1e-9 || up.cross(dir).norm() < 1e-9) {
    throw InputError(file.string() + ": cam_dir and cam_up must be non-zero and not parallel");
  }
  const Eigen::Vector3d z = dir.normalized();
  const Eigen::Vector3d x = up.cross(z).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d R;
  R << x, y, z;
  return MakeSE3(R, vectors["cam_pos"]);
}

cv::Mat ReadIclRawDepth(const std::filesystem::path& file, const PinholeCamera& camera,
                        double unit_m) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string() + ": file not found");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  cv::Mat depth(camera.height, camera.width, CV_32FC1);
  const char* p = text.c_str();
  const std::size_t expected = static_cast<std::size_t>(camera.width) * camera.height;
  for (std::size_t i = 0; i < expected; ++i) {
    char* end = nullptr;
    const double range = std::strtod(p, &end);
    if (end == p) {
      throw InputError(file.string() + ": holds " + std::to_string(i) + " values, expected " +
                       std::to_string(expected) + " (" + std::to_string(camera.width) + "x" +
                       std::to_string(camera.height) + ")");
    }
    p = end;
    const int u = static_cast<int>(i % camera.width);
    const int v = static_cast<int>(i / camera.width);
    depth.at<float>(v, u) =
        std::isfinite(range) && range > 0.0
            ? static_cast<float>(camera.RangeToDepth(u, v, range * unit_m))
            : 0.0f;
  }
  return depth;
}

}  // namespace reefmap
