#pragma once
// The one interface every mapper implements (surfel, OctoMap, voxel, pixel-surfel, peers).
//
// A mapper is constructed with the sequence's camera and class list, receives frames in order
// through Integrate(), and is finished once. It exports its map as plain data (MapCloud /
// MapMesh), its optimised keyframes (KeyframeTrajectory) and its native representation
// (VisitNativeOutputs); file writers (PLY, PCD, .ot) live in datasets/ so that core/ stays free
// of files. Callers never need the concrete type.
//
// Adding a mapper: derive from Mapper, pass the camera to its constructor, and implement
// DoIntegrate() (called only for frames that passed Frame::ValidateForIntegration; it returns a
// non-ok status to reject a frame for a reason of its own, before changing the map, and reports
// the same stage names for every accepted frame), ExportCloud() and MapSize(). Integrate()
// counts the frames; Stats() adds those counts to MapSize().

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "reefmap/core/class_list.h"
#include "reefmap/core/frame.h"
#include "reefmap/core/geometry/pinhole_camera.h"
#include "reefmap/core/geometry/se3.h"
#include "reefmap/core/status.h"

namespace octomap {
class OcTree;
}  // namespace octomap

namespace reefmap {

// Wall and CPU time of one stage, milliseconds. CPU time is that of the mapping thread(s): the
// thread that called Integrate() plus what parallel-loop helpers spent on its loops
// (ThreadCpuMs, core/parallelism.h). Unlike wall time it does not grow while the threads wait
// for a core that another process holds.
struct StageLap {
  double wall_ms = 0.0;
  double cpu_ms = 0.0;

  StageLap operator+(const StageLap& o) const { return {wall_ms + o.wall_ms, cpu_ms + o.cpu_ms}; }
  StageLap operator-(const StageLap& o) const { return {wall_ms - o.wall_ms, cpu_ms - o.cpu_ms}; }
};

// Wall time of each pipeline stage for one frame, in milliseconds, in pipeline order, and the
// CPU time of each (cpu_ms[i] belongs to stages_ms[i]; NaN where a stage was added without it).
struct StageTimings {
  std::vector<std::pair<std::string, double>> stages_ms;
  std::vector<double> cpu_ms;

  // A stage with wall time only (CPU time unknown).
  void Add(const std::string& stage, double ms) {
    stages_ms.emplace_back(stage, ms);
    cpu_ms.push_back(std::numeric_limits<double>::quiet_NaN());
  }
  void Add(const std::string& stage, const StageLap& lap) {
    stages_ms.emplace_back(stage, lap.wall_ms);
    cpu_ms.push_back(lap.cpu_ms);
  }
  double TotalMs() const {
    double total = 0.0;
    for (const auto& s : stages_ms) total += s.second;
    return total;
  }
  // Σ CPU time over the stages; NaN when a stage has none.
  double TotalCpuMs() const {
    double total = 0.0;
    for (std::size_t i = 0; i < stages_ms.size(); ++i) {
      total += i < cpu_ms.size() ? cpu_ms[i] : std::numeric_limits<double>::quiet_NaN();
    }
    return total;
  }
  // CPU time of stage i (NaN when unknown).
  double CpuMs(std::size_t i) const {
    return i < cpu_ms.size() ? cpu_ms[i] : std::numeric_limits<double>::quiet_NaN();
  }
};

// One exported map element: a surfel, a voxel centre or a surface point.
struct MapElement {
  Eigen::Vector3f p_W = Eigen::Vector3f::Zero();  // position, world frame, metres
  Eigen::Vector3f n_W = Eigen::Vector3f::Zero();  // unit normal (zero when unknown)
  float radius_m = 0.0f;     // surfel radius, or half the voxel size
  float area_m2 = 0.0f;      // surface area the element stands for (πr², voxel face area, …)
  std::uint16_t label = kUnknownClassId;  // fused class id
  float confidence = 0.0f;   // probability of `label`
  float entropy = 0.0f;      // entropy of the class distribution, nats
  float weight = 0.0f;       // fusion weight / observation count
  std::uint8_t r = 0, g = 0, b = 0;
};

struct MapCloud {
  std::vector<MapElement> elements;
};

// Triangle mesh output (marching cubes, surfel discs).
struct MapMesh {
  std::vector<Eigen::Vector3f> vertices_W;
  std::vector<Eigen::Vector3i> triangles;
  std::vector<std::uint16_t> vertex_labels;  // optional, one per vertex
  std::vector<Eigen::Matrix<std::uint8_t, 3, 1>> vertex_colours;  // optional, one per vertex
};

// Counts over the run so far, in the manner of Ceres' Solver::Summary: Mapper::Stats() fills
// every field, BriefReport() gives them in one line.
struct MapperStats {
  std::size_t frames_integrated = 0;
  std::size_t frames_rejected = 0;   // NaN pose, wrong size, … (never silently dropped)
  std::size_t num_elements = 0;      // surfels / occupied voxels / surface points
  std::size_t map_bytes = 0;         // memory held by the map representation
  std::size_t bytes_per_element = 0;
  std::size_t keyframes = 0;         // KeyframeTrajectory().size(); 0 without a pose graph

  // "12 frames integrated, 1 rejected; 3400 elements, 0.41 MB (120 bytes each); 5 keyframes"
  // (the keyframe part only when there are keyframes).
  std::string BriefReport() const;
};

// What Integrate() did with one frame.
struct IntegrateResult {
  Status status = Status::Ok();  // not ok: frame rejected (the message names frame and reason)
  StageTimings timings;
};

// One keyframe of a pose-graph mapper, after its last optimisation.
struct KeyframePose {
  std::size_t frame_index = 0;    // Frame::index of the frame that became the keyframe
  double stamp = 0.0;             // seconds
  SE3d T_W_K = SE3d::Identity();  // optimised pose
  std::optional<SE3d> T_W_K_gt;   // the frame's ground truth, when the sequence has one
};

// Receives a mapper's map in its native representation, so that a file layer (datasets/map_io)
// can write it without the mapper doing file I/O or the caller knowing the mapper's type. One
// method per representation; a mapper with a new one adds a method here (and its writer).
class NativeOutputVisitor {
 public:
  virtual ~NativeOutputVisitor() = default;
  // An occupancy octree (for octovis) and its occupied voxels with their labels, which the tree
  // itself cannot carry.
  virtual void OccupancyOctree(const octomap::OcTree& tree, const MapCloud& labelled_voxels) = 0;
};

class Mapper {
 public:
  virtual ~Mapper() = default;

  // Registry name, e.g. "surfel", "octomap", "voxel".
  virtual std::string Name() const = 0;

  // Fuses one frame. A frame with a non-finite pose or images that do not match the camera is
  // rejected here (status not ok, the message naming the frame) and never reaches DoIntegrate();
  // a frame DoIntegrate() rejects is counted the same way. A rejected frame leaves the map
  // unchanged.
  IntegrateResult Integrate(const Frame& frame);

  // Called once after the last frame (final pruning, pose-graph optimisation, …).
  virtual void Finish() {}

  virtual MapCloud ExportCloud() const = 0;
  // Optional surface mesh; empty when the representation has none.
  virtual MapMesh ExportMesh() const { return {}; }

  // The keyframes after the last optimisation, in creation order; empty for a mapper without a
  // pose graph (it maps with the input poses unchanged).
  virtual std::vector<KeyframePose> KeyframeTrajectory() const { return {}; }

  // Hands the map in its native representation, if it has one besides ExportCloud(), to
  // `visitor`; the default has none.
  virtual void VisitNativeOutputs(NativeOutputVisitor& /*visitor*/) const {}

  // The frame counts of Integrate() and the keyframe count, with the map's size (MapSize()).
  MapperStats Stats() const;

 protected:
  // `camera` is the one Integrate() checks frames against (the mapper validates it).
  explicit Mapper(const PinholeCamera& camera) : camera_(camera) {}

  const PinholeCamera& camera() const { return camera_; }

  // Integrates a frame that passed Frame::ValidateForIntegration(camera()). May reject it (status
  // not ok) for a reason of its own, leaving the map unchanged. Every accepted frame reports the
  // same stage names in the same order, also a frame without any valid depth.
  virtual IntegrateResult DoIntegrate(const Frame& frame) = 0;

  // num_elements, map_bytes and bytes_per_element of the map; Stats() fills the other fields.
  virtual MapperStats MapSize() const = 0;

  // Counts a frame as integrated or rejected by its status; for a mapper's own entry points
  // besides Integrate() (SurfelMapper::IntegrateSuperpixels).
  IntegrateResult Counted(IntegrateResult result);

 private:
  PinholeCamera camera_;
  std::size_t frames_integrated_ = 0;
  std::size_t frames_rejected_ = 0;
};

}  // namespace reefmap
