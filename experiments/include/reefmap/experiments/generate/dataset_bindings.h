#pragma once
// Bind functions (options_binding.h) for the datasets/ Options structs a generator spec exposes:
// every scene kind, the camera, the renderer, the noise models, the diver and the scripted paths.
// Each names its fields once; the same function reads YAML and writes the resolved spec.

#include <Eigen/Core>

#include "reefmap/core/geometry/pinhole_camera.h"
#include "reefmap/datasets/noise/camera_noise.h"
#include "reefmap/datasets/noise/depth_noise.h"
#include "reefmap/datasets/noise/pose_drift.h"
#include "reefmap/datasets/noise/segmentation_noise.h"
#include "reefmap/datasets/render/render_options.h"
#include "reefmap/datasets/scenes/scene_registry.h"
#include "reefmap/datasets/trajectory/scripted_paths.h"
#include "reefmap/experiments/options_binding.h"

namespace reefmap {

// A 3-vector as a YAML list of three numbers.
void BindVector3(FieldBinder& b, const char* name, Eigen::Vector3d& value);

void Bind(FieldBinder& b, FlatSeabedOptions& o);
void Bind(FieldBinder& b, SinusoidalSeabedOptions& o);
void Bind(FieldBinder& b, CoralReefOptions& o);
void Bind(FieldBinder& b, IndoorRoomOptions& o);
void Bind(FieldBinder& b, FaultScarpOptions& o);
void Bind(FieldBinder& b, DiverOptions& o);
void Bind(FieldBinder& b, MeshFileOptions& o);
// Binds whichever scene kind `spec` holds.
void Bind(FieldBinder& b, SceneSpec& spec);

void Bind(FieldBinder& b, PinholeCamera& o);
// Shading, underwater model, clip range and threads; what to render is the generator's choice.
void Bind(FieldBinder& b, RenderOptions& o);
void Bind(FieldBinder& b, CameraNoiseOptions& o);
void Bind(FieldBinder& b, DepthNoiseOptions& o);
// confusion_matrix is a flat row-major list of n² numbers (rows = true class, in the sequence's
// class order); boundary shifts are the parallel lists boundary_shift_class_ids and
// boundary_shift_px.
void Bind(FieldBinder& b, SegmentationNoiseOptions& o);
void Bind(FieldBinder& b, PoseDriftOptions& o);

// Path parameters without the timing; rate_hz and speed_mps are bound by the trajectory block.
void Bind(FieldBinder& b, LawnmowerOptions& o);
void Bind(FieldBinder& b, OrbitOptions& o);
void Bind(FieldBinder& b, StraightLineOptions& o);
void Bind(FieldBinder& b, LoopOptions& o);

}  // namespace reefmap
