#include "reefmap/datasets/trajectory/scripted_paths.h"

#include <cmath>
#include <string>
#include <vector>

namespace reefmap {
namespace {

constexpr double kPi = 3.14159265358979323846;

Status CheckPositive(double v, const std::string& field) {
  if (std::isfinite(v) && v > 0.0) return Status::Ok();
  return Status::Error(field + " must be finite and > 0 (got " + std::to_string(v) + ")");
}

Status CheckPitch(double pitch_down_deg) {
  if (pitch_down_deg >= 0.0 && pitch_down_deg < 90.0) return Status::Ok();
  return Status::Error("pitch_down_deg must lie in [0, 90)");
}

// Looking along horizontal `heading` pitched down; image up is the vertical part of world up.
SE3d Pitched(const Eigen::Vector3d& eye, const Eigen::Vector3d& heading, double pitch_down_deg) {
  const double pitch = pitch_down_deg * kPi / 180.0;
  const Eigen::Vector3d h = Eigen::Vector3d(heading.x(), heading.y(), 0.0).normalized();
  const Eigen::Vector3d forward = std::cos(pitch) * h - std::sin(pitch) * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d up = std::sin(pitch) * h + std::cos(pitch) * Eigen::Vector3d::UnitZ();
  return LookAt(eye, eye + forward, up);
}

// Samples a polyline at arc-length steps of step_m, starting at its first point.
void SamplePolyline(const std::vector<Eigen::Vector3d>& points, double step_m,
                    std::vector<Eigen::Vector3d>* positions) {
  double carried = 0.0;  // arc length into the current segment where the next sample falls
  positions->push_back(points.front());
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const Eigen::Vector3d d = points[i + 1] - points[i];
    const double length = d.norm();
    double s = step_m - carried;
    for (; s <= length + 1e-9; s += step_m) positions->push_back(points[i] + d * (s / length));
    carried = length - (s - step_m);
  }
}

Trajectory Stamp(const std::vector<SE3d>& poses, const PathTiming& t) {
  Trajectory out(poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    out[i] = {t.start_stamp_s + static_cast<double>(i) / t.frame_rate_hz, poses[i]};
  }
  return out;
}

}  // namespace

SE3d LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
            const Eigen::Vector3d& image_up_W) {
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = (-image_up_W).cross(z).normalized();  // y (down) × z
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d R;
  R << x, y, z;
  return MakeSE3(R, eye);
}

Status PathTiming::Validate() const {
  if (Status s = CheckPositive(speed_mps, "speed_mps"); !s) return s;
  if (Status s = CheckPositive(frame_rate_hz, "frame_rate_hz"); !s) return s;
  if (!std::isfinite(start_stamp_s)) return Status::Error("start_stamp_s must be finite");
  return Status::Ok();
}

Status LawnmowerOptions::Validate() const {
  if (!(x_max_m > x_min_m)) return Status::Error("x_max_m must be greater than x_min_m");
  if (!(y_max_m >= y_min_m)) return Status::Error("y_max_m must be >= y_min_m");
  if (Status s = CheckPositive(line_spacing_m, "line_spacing_m"); !s) return s;
  if (!std::isfinite(altitude_z_m)) return Status::Error("altitude_z_m must be finite");
  return timing.Validate().WithContext("timing.");
}

Status OrbitOptions::Validate() const {
  if (!centre_m.allFinite()) return Status::Error("centre_m must be finite");
  if (Status s = CheckPositive(radius_m, "radius_m"); !s) return s;
  if (!std::isfinite(height_above_m)) return Status::Error("height_above_m must be finite");
  if (Status s = CheckPositive(revolutions, "revolutions"); !s) return s;
  return timing.Validate().WithContext("timing.");
}

Status StraightLineOptions::Validate() const {
  if (!start_m.allFinite() || !end_m.allFinite()) {
    return Status::Error("start_m and end_m must be finite");
  }
  const Eigen::Vector3d d = end_m - start_m;
  if (std::hypot(d.x(), d.y()) < 1e-6) {
    return Status::Error("end_m must differ horizontally from start_m (the heading is undefined)");
  }
  if (Status s = CheckPitch(pitch_down_deg); !s) return s;
  return timing.Validate().WithContext("timing.");
}

Status LoopOptions::Validate() const {
  if (!centre_m.allFinite()) return Status::Error("centre_m must be finite");
  if (Status s = CheckPositive(radius_m, "radius_m"); !s) return s;
  if (Status s = CheckPitch(pitch_down_deg); !s) return s;
  return timing.Validate().WithContext("timing.");
}

Trajectory MakeLawnmower(const LawnmowerOptions& o) {
  o.Validate().WithContext("trajectory.lawnmower.").ThrowIfError();
  std::vector<Eigen::Vector3d> corners;
  const int lines = 1 + static_cast<int>(std::floor((o.y_max_m - o.y_min_m) / o.line_spacing_m + 1e-9));
  for (int k = 0; k < lines; ++k) {
    const double y = o.y_min_m + k * o.line_spacing_m;
    const bool forward = k % 2 == 0;
    corners.emplace_back(forward ? o.x_min_m : o.x_max_m, y, o.altitude_z_m);
    corners.emplace_back(forward ? o.x_max_m : o.x_min_m, y, o.altitude_z_m);
  }
  std::vector<Eigen::Vector3d> positions;
  SamplePolyline(corners, o.timing.speed_mps / o.timing.frame_rate_hz, &positions);
  std::vector<SE3d> poses;
  for (const Eigen::Vector3d& p : positions) {
    poses.push_back(LookAt(p, p - Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX()));
  }
  return Stamp(poses, o.timing);
}

Trajectory MakeOrbit(const OrbitOptions& o) {
  o.Validate().WithContext("trajectory.orbit.").ThrowIfError();
  const double length = 2.0 * kPi * o.radius_m * o.revolutions;
  const int steps = std::max(1, static_cast<int>(std::lround(
                                    length / (o.timing.speed_mps / o.timing.frame_rate_hz))));
  std::vector<SE3d> poses;
  for (int i = 0; i <= steps; ++i) {
    const double a = 2.0 * kPi * o.revolutions * i / steps;
    const Eigen::Vector3d eye =
        o.centre_m + Eigen::Vector3d(o.radius_m * std::cos(a), o.radius_m * std::sin(a), o.height_above_m);
    poses.push_back(LookAt(eye, o.centre_m, Eigen::Vector3d::UnitZ()));
  }
  return Stamp(poses, o.timing);
}

Trajectory MakeStraightLine(const StraightLineOptions& o) {
  o.Validate().WithContext("trajectory.straight_line.").ThrowIfError();
  std::vector<Eigen::Vector3d> positions;
  SamplePolyline({o.start_m, o.end_m}, o.timing.speed_mps / o.timing.frame_rate_hz, &positions);
  const Eigen::Vector3d heading = o.end_m - o.start_m;
  std::vector<SE3d> poses;
  for (const Eigen::Vector3d& p : positions) poses.push_back(Pitched(p, heading, o.pitch_down_deg));
  return Stamp(poses, o.timing);
}

Trajectory MakeLoop(const LoopOptions& o) {
  o.Validate().WithContext("trajectory.loop.").ThrowIfError();
  const double length = 2.0 * kPi * o.radius_m;
  const int steps = std::max(3, static_cast<int>(std::lround(
                                    length / (o.timing.speed_mps / o.timing.frame_rate_hz))));
  std::vector<SE3d> poses;
  for (int i = 0; i < steps; ++i) {
    const double a = 2.0 * kPi * i / steps;
    const Eigen::Vector3d eye = o.centre_m + o.radius_m * Eigen::Vector3d(std::cos(a), std::sin(a), 0);
    const Eigen::Vector3d heading(-std::sin(a), std::cos(a), 0.0);  // counter-clockwise tangent
    poses.push_back(Pitched(eye, heading, o.pitch_down_deg));
  }
  poses.push_back(poses.front());  // close the loop exactly, without round-off
  return Stamp(poses, o.timing);
}

}  // namespace reefmap
