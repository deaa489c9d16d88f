#include "reefmap/core/navigation/elevation_map.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "reefmap/core/option_checks.h"

namespace reefmap {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::int64_t FloorMod(std::int64_t a, std::int64_t n) {
  const std::int64_t r = a % n;
  return r < 0 ? r + n : r;
}

}  // namespace

PointNoiseOptions PointNoiseOptions::Kinect() {
  PointNoiseOptions o;
  o.model = PointNoiseModel::kKinect;
  return o;
}

PointNoiseOptions PointNoiseOptions::Stereo() {
  PointNoiseOptions o;
  o.model = PointNoiseModel::kStereo;
  return o;
}

Status PointNoiseOptions::Validate() const {
  REEFMAP_RETURN_IF_ERROR(NonNegative(kinect_a_m, "kinect_a_m"));
  REEFMAP_RETURN_IF_ERROR(NonNegative(kinect_b_per_m, "kinect_b_per_m"));
  if (!std::isfinite(kinect_c_m)) return Status::Error("kinect_c_m must be finite");
  REEFMAP_RETURN_IF_ERROR(NonNegative(kinect_lateral_factor, "kinect_lateral_factor"));
  REEFMAP_RETURN_IF_ERROR(Positive(stereo_focal_px, "stereo_focal_px"));
  REEFMAP_RETURN_IF_ERROR(Positive(stereo_baseline_m, "stereo_baseline_m"));
  REEFMAP_RETURN_IF_ERROR(Positive(stereo_disparity_sigma_px, "stereo_disparity_sigma_px"));
  REEFMAP_RETURN_IF_ERROR(Positive(constant_sigma_m, "constant_sigma_m"));
  return Status::Ok();
}

double PointNoiseOptions::DepthSigma(double z_m) const {
  switch (model) {
    case PointNoiseModel::kKinect:
      return kinect_a_m + kinect_b_per_m * (z_m - kinect_c_m) * (z_m - kinect_c_m);
    case PointNoiseModel::kStereo:
      return z_m * z_m * stereo_disparity_sigma_px / (stereo_focal_px * stereo_baseline_m);
    case PointNoiseModel::kConstant:
      return constant_sigma_m;
  }
  return constant_sigma_m;
}

double PointNoiseOptions::LateralSigma(double z_m) const {
  switch (model) {
    case PointNoiseModel::kKinect:
      return kinect_lateral_factor * z_m;
    // One pixel of a stereo pair subtends z / f metres; the lateral error is well below it.
    case PointNoiseModel::kStereo:
      return z_m / stereo_focal_px;
    case PointNoiseModel::kConstant:
      return 0.0;
  }
  return 0.0;
}

Status ElevationMapOptions::Validate() const {
  REEFMAP_RETURN_IF_ERROR(Positive(resolution_m, "resolution_m"));
  REEFMAP_RETURN_IF_ERROR(Positive(length_m, "length_m"));
  if (length_m / resolution_m < 2.0 || length_m / resolution_m > 1e4)
    return Status::Error("length_m / resolution_m must be in [2, 10000] cells");
  REEFMAP_RETURN_IF_ERROR(noise.Validate().WithContext("noise."));
  REEFMAP_RETURN_IF_ERROR(Positive(mahalanobis_gate, "mahalanobis_gate"));
  REEFMAP_RETURN_IF_ERROR(Positive(min_variance_m2, "min_variance_m2"));
  if (!(std::isfinite(max_variance_m2) && max_variance_m2 >= min_variance_m2))
    return Status::Error("max_variance_m2 must be finite and >= min_variance_m2");
  REEFMAP_RETURN_IF_ERROR(NonNegative(multi_height_noise_m2, "multi_height_noise_m2"));
  return Status::Ok();
}

int ElevationMapOptions::CellsPerSide() const {
  return static_cast<int>(std::lround(length_m / resolution_m));
}

ElevationMap::ElevationMap(const ElevationMapOptions& options)
    : options_(options), n_(options.CellsPerSide()) {
  height_.assign(static_cast<std::size_t>(n_) * n_, kNaN);
  variance_.assign(static_cast<std::size_t>(n_) * n_, kNaN);
  start_ix_ = start_iy_ = -n_ / 2;
}

std::int64_t ElevationMap::CellIndex(double coordinate_m) const {
  return static_cast<std::int64_t>(std::floor(coordinate_m / options_.resolution_m));
}

double ElevationMap::CellCentre(std::int64_t index) const {
  return (static_cast<double>(index) + 0.5) * options_.resolution_m;
}

bool ElevationMap::InWindow(std::int64_t ix, std::int64_t iy) const {
  return ix >= start_ix_ && ix < start_ix_ + n_ && iy >= start_iy_ && iy < start_iy_ + n_;
}

std::size_t ElevationMap::Slot(std::int64_t ix, std::int64_t iy) const {
  return static_cast<std::size_t>(FloorMod(iy, n_) * n_ + FloorMod(ix, n_));
}

const double* ElevationMap::SlotAddress(std::int64_t ix, std::int64_t iy) const {
  return &height_[Slot(ix, iy)];
}

void ElevationMap::ClearColumn(std::int64_t ix) {
  const std::int64_t col = FloorMod(ix, n_);
  for (int r = 0; r < n_; ++r) {
    height_[r * n_ + col] = kNaN;
    variance_[r * n_ + col] = kNaN;
  }
}

void ElevationMap::ClearRow(std::int64_t iy) {
  const std::size_t row = static_cast<std::size_t>(FloorMod(iy, n_)) * n_;
  std::fill(height_.begin() + row, height_.begin() + row + n_, kNaN);
  std::fill(variance_.begin() + row, variance_.begin() + row + n_, kNaN);
}

void ElevationMap::MoveTo(double x_m, double y_m) {
  const std::int64_t new_ix = CellIndex(x_m) - n_ / 2;
  const std::int64_t new_iy = CellIndex(y_m) - n_ / 2;
  // Clear the slots of every column/row that leaves the window; a jump of a whole window or
  // more clears everything once.
  auto shift = [&](std::int64_t old_start, std::int64_t new_start, bool columns) {
    const std::int64_t d = new_start - old_start;
    if (d == 0) return;
    const std::int64_t count = std::min<std::int64_t>(std::llabs(d), n_);
    for (std::int64_t k = 0; k < count; ++k) {
      const std::int64_t leaving = d > 0 ? old_start + k : old_start + n_ - 1 - k;
      columns ? ClearColumn(leaving) : ClearRow(leaving);
    }
  };
  shift(start_ix_, new_ix, true);
  shift(start_iy_, new_iy, false);
  start_ix_ = new_ix;
  start_iy_ = new_iy;
}

bool ElevationMap::FuseHeight(double x_m, double y_m, double height_m, double variance_m2,
                              ElevationUpdateSummary* summary) {
  const std::int64_t ix = CellIndex(x_m), iy = CellIndex(y_m);
  if (!InWindow(ix, iy) || !std::isfinite(height_m) || !(variance_m2 > 0.0)) {
    if (summary) ++summary->outside;
    return false;
  }
  const double var_p = std::clamp(variance_m2, options_.min_variance_m2, options_.max_variance_m2);
  const std::size_t s = Slot(ix, iy);
  double& h = height_[s];
  double& var_h = variance_[s];
  if (std::isnan(h)) {
    h = height_m;
    var_h = var_p;
    if (summary) ++summary->initialised;
    return true;
  }
  const double mahalanobis = std::abs(height_m - h) / std::sqrt(var_h);
  if (mahalanobis > options_.mahalanobis_gate) {
    if (height_m > h) {
      h = height_m;
      var_h = var_p;
      if (summary) ++summary->taken_over;
    } else {
      var_h = std::min(var_h + options_.multi_height_noise_m2, options_.max_variance_m2);
      if (summary) ++summary->rejected_lower;
    }
    return true;
  }
  // Eq. 2.3.
  const double denom = var_p + var_h;
  h = (var_p * h + var_h * height_m) / denom;
  var_h = std::clamp(var_h * var_p / denom, options_.min_variance_m2, options_.max_variance_m2);
  if (summary) ++summary->fused;
  return true;
}

ElevationUpdateSummary ElevationMap::Integrate(const std::vector<Eigen::Vector3d>& points_W,
                                               const SE3d& T_W_S) {
  ElevationUpdateSummary summary;
  summary.points = points_W.size();
  const SE3d T_S_W = Inverse(T_W_S);
  // Row 2 of R_W_S maps a sensor-frame covariance to the variance of world z.
  const Eigen::Vector3d r = T_W_S.linear().row(2).transpose();
  const Eigen::Vector3d r2 = r.cwiseProduct(r);
  for (const Eigen::Vector3d& p_W : points_W) {
    const double z_S = (T_S_W * p_W).z();
    if (!(z_S > 0.0)) {
      ++summary.outside;
      continue;
    }
    const double sz = options_.noise.DepthSigma(z_S);
    const double sl = options_.noise.LateralSigma(z_S);
    const double var = r2.x() * sl * sl + r2.y() * sl * sl + r2.z() * sz * sz;
    FuseHeight(p_W.x(), p_W.y(), p_W.z(), var, &summary);
  }
  return summary;
}

ElevationGrid ElevationMap::Snapshot() const {
  ElevationGrid g;
  g.cells_per_side = n_;
  g.resolution_m = options_.resolution_m;
  g.x_min_m = static_cast<double>(start_ix_) * options_.resolution_m;
  g.y_min_m = static_cast<double>(start_iy_) * options_.resolution_m;
  g.height_m.assign(static_cast<std::size_t>(n_) * n_, kNaN);
  for (int row = 0; row < n_; ++row) {
    for (int col = 0; col < n_; ++col) {
      g.height_m[static_cast<std::size_t>(row) * n_ + col] = height_[Slot(start_ix_ + col, start_iy_ + row)];
    }
  }
  return g;
}

HeightQuery ElevationMap::Cell(std::int64_t ix, std::int64_t iy) const {
  HeightQuery q;
  if (!InWindow(ix, iy)) return q;
  const std::size_t s = Slot(ix, iy);
  if (std::isnan(height_[s])) return q;
  q.valid = true;
  q.height_m = height_[s];
  q.variance_m2 = variance_[s];
  return q;
}

HeightQuery ElevationMap::Height(double x_m, double y_m) const {
  const double fx = x_m / options_.resolution_m - 0.5;
  const double fy = y_m / options_.resolution_m - 0.5;
  const std::int64_t ix = static_cast<std::int64_t>(std::floor(fx));
  const std::int64_t iy = static_cast<std::int64_t>(std::floor(fy));
  const double ax = fx - static_cast<double>(ix);
  const double ay = fy - static_cast<double>(iy);
  double w_sum = 0.0, h_sum = 0.0, v_sum = 0.0;
  for (int dy = 0; dy < 2; ++dy) {
    for (int dx = 0; dx < 2; ++dx) {
      const HeightQuery c = Cell(ix + dx, iy + dy);
      if (!c.valid) continue;
      const double w = (dx ? ax : 1.0 - ax) * (dy ? ay : 1.0 - ay);
      w_sum += w;
      h_sum += w * c.height_m;
      v_sum += w * c.variance_m2;
    }
  }
  HeightQuery q;
  if (w_sum <= 1e-12) return q;
  q.valid = true;
  q.height_m = h_sum / w_sum;
  q.variance_m2 = v_sum / w_sum;
  return q;
}

}  // namespace reefmap
