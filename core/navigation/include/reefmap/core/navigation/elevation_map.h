#pragma once
// Robot-centric elevation map after Fankhauser et al. (2014), thesis §2.3 and eq. 2.3.
//
// A square window of N×N cells (height + variance per cell) that follows the robot. The cells
// are stored in a circular buffer indexed by world cell index modulo N, so moving the window
// only clears the rows and columns that leave it; cells that stay keep their memory slot and
// nothing is copied.
//
// Fusion of a height measurement (p̃, σp²) into a cell (ĥ⁻, σh²⁻), eq. 2.3:
//   ĥ⁺ = (σp² ĥ⁻ + σh²⁻ p̃) / (σp² + σh²⁻),   σh²⁺ = σh²⁻ σp² / (σh²⁻ + σp²).
// Multi-height rule (Fankhauser et al. 2014 §III-B and their elevation_mapping code): a
// measurement whose Mahalanobis distance |p̃ − ĥ| / σh exceeds the gate is not fused. If it lies
// ABOVE the cell, the cell takes it over (ĥ = p̃, σh² = σp²): the map keeps the highest surface,
// which is what a vehicle must clear. If it lies BELOW, it is dropped and the cell's variance
// grows by multi_height_noise_m2, so a surface that really moved down is eventually accepted
// while single outliers are ignored.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "reefmap/core/geometry/se3.h"
#include "reefmap/core/status.h"
#include "reefmap/core/enum_names.h"

namespace reefmap {

// Range-dependent noise of the points that feed the map (named apart from the renderer's
// DepthNoiseOptions in datasets/noise, which corrupts depth images).
enum class PointNoiseModel {
  kKinect,  // σz = a + b·(z − c)², σlateral = l·z (Nguyen et al. 2012, Fankhauser et al. 2014)
  kStereo,    // σz = z²·σd / (f·B): disparity noise σd px, focal length f px, baseline B m
  kConstant,  // σz = constant_sigma_m, no lateral noise
};
template <>
struct EnumNames<PointNoiseModel> {
  static constexpr const char* kWhat = "depth noise model";
  static constexpr EnumNameEntry<PointNoiseModel> kTable[] = {
      {PointNoiseModel::kKinect, "kinect"},
      {PointNoiseModel::kStereo, "stereo"},
      {PointNoiseModel::kConstant, "constant"},
  };
};

struct PointNoiseOptions {
  PointNoiseModel model = PointNoiseModel::kStereo;  // which σ(z) model to use
  double kinect_a_m = 0.0012;                        // Kinect σz constant term, metres
  double kinect_b_per_m = 0.0019;                    // Kinect σz quadratic coefficient, 1/m
  double kinect_c_m = 0.4;                           // Kinect σz quadratic centre, metres
  double kinect_lateral_factor = 0.0014;             // Kinect σlateral / z (dimensionless)
  double stereo_focal_px = 350.0;   // stereo focal length, pixels (ZED2-like at 672 px width)
  double stereo_baseline_m = 0.12;  // stereo baseline, metres (ZED2: 0.12)
  double stereo_disparity_sigma_px = 0.2;  // stereo disparity noise σd, pixels
  double constant_sigma_m = 0.02;          // σz of the constant model, metres

  // Presets: Kinect (Fankhauser's parameters) and a ZED2-like stereo camera.
  static PointNoiseOptions Kinect();
  static PointNoiseOptions Stereo();

  Status Validate() const;
  // Standard deviations along the ray (depth) and across it at z-depth z_m.
  double DepthSigma(double z_m) const;
  double LateralSigma(double z_m) const;
};

struct ElevationMapOptions {
  double resolution_m = 0.1;      // cell edge length, metres
  double length_m = 12.0;         // window edge length, metres (rounded to whole cells)
  PointNoiseOptions noise;        // sensor variance model giving σp² of each point (eq. 2.3)
  double mahalanobis_gate = 2.5;  // |p̃ − ĥ| / σh above which a point is not fused (Fankhauser)
  double min_variance_m2 = 1e-6;  // lower bound on a cell's variance, m² (keeps the cell adaptive)
  double max_variance_m2 = 1.0;   // upper bound on a cell's variance, m²
  double multi_height_noise_m2 = 9e-7;  // variance added per lower point beyond the gate, m²

  Status Validate() const;
  int CellsPerSide() const;
};

// Result of a height query.
struct HeightQuery {
  bool valid = false;        // false: no observed cell near (x, y)
  double height_m = 0.0;     // interpolated terrain height, world z, metres
  double variance_m2 = 0.0;  // interpolated variance, m²
};

// Counts from one Integrate call.
struct ElevationUpdateSummary {
  std::size_t points = 0;          // points given
  std::size_t outside = 0;         // outside the window or behind the sensor
  std::size_t initialised = 0;     // first measurement of an empty cell
  std::size_t fused = 0;           // Kalman fusion, eq. 2.3
  std::size_t taken_over = 0;      // higher beyond the gate: cell reset to the point
  std::size_t rejected_lower = 0;  // lower beyond the gate: dropped, variance inflated
};

// A copy of the window's cells, for figures (thesis Fig. 3.5): cell (col, row) covers
// x ∈ [x_min_m + col·r, x_min_m + (col+1)·r), y ∈ [y_min_m + row·r, …), r = resolution_m.
struct ElevationGrid {
  int cells_per_side = 0;
  double resolution_m = 0.0;
  double x_min_m = 0.0, y_min_m = 0.0;  // lower corner of the window, world frame
  std::vector<double> height_m;         // row-major (row = y), NaN = not observed
};

class ElevationMap {
 public:
  explicit ElevationMap(const ElevationMapOptions& options);  // options must Validate()

  const ElevationMapOptions& options() const { return options_; }
  int cells_per_side() const { return n_; }

  // Centres the window on the cell containing (x, y). Cells that leave the window are cleared;
  // cells that stay keep their values and their storage slot.
  void MoveTo(double x_m, double y_m);

  // Fuses world-frame points measured by a sensor at pose T_W_S (camera frame: z along the
  // optical axis). Each point's height variance is the world-z component of its sensor
  // covariance diag(σlat², σlat², σz²) rotated into the world frame.
  ElevationUpdateSummary Integrate(const std::vector<Eigen::Vector3d>& points_W, const SE3d& T_W_S);

  // Fuses one height measurement with variance into the cell containing (x, y), eq. 2.3 plus
  // the gate and bounds described above. Returns false if (x, y) is outside the window.
  bool FuseHeight(double x_m, double y_m, double height_m, double variance_m2,
                  ElevationUpdateSummary* summary = nullptr);

  // Bilinear interpolation between the four cell centres around (x, y), renormalised over the
  // observed ones (exact on a plane when all four are observed). Invalid if none is observed.
  HeightQuery Height(double x_m, double y_m) const;

  // Raw cell access by world cell index; valid=false when not observed or not in the window.
  HeightQuery Cell(std::int64_t ix, std::int64_t iy) const;
  std::int64_t CellIndex(double coordinate_m) const;  // world cell index along x or y
  double CellCentre(std::int64_t index) const;        // world coordinate of a cell centre

  // Window extent in world cell indices: [start, start + cells_per_side()).
  std::int64_t start_ix() const { return start_ix_; }
  std::int64_t start_iy() const { return start_iy_; }

  // The window's heights in world order (the circular buffer unrolled).
  ElevationGrid Snapshot() const;

  // Address of the storage slot of a world cell (for tests that check no data moves).
  const double* SlotAddress(std::int64_t ix, std::int64_t iy) const;

 private:
  bool InWindow(std::int64_t ix, std::int64_t iy) const;
  std::size_t Slot(std::int64_t ix, std::int64_t iy) const;
  void ClearColumn(std::int64_t ix);
  void ClearRow(std::int64_t iy);

  ElevationMapOptions options_;
  int n_ = 0;
  std::int64_t start_ix_ = 0, start_iy_ = 0;
  std::vector<double> height_;    // n×n, NaN = not observed
  std::vector<double> variance_;  // n×n
};

}  // namespace reefmap
