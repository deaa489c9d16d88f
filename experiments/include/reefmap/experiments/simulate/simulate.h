#pragma once
// `reefmap simulate <mission.yaml> --out <dir>`: runs one closed-loop mission on the rendered
// scene and writes, atomically (staged folder, renamed when complete):
//
//   config.resolved.yaml    every setting, seed included
//   metrics.json            the mission metrics and timings
//   robot.tum               body pose per control step (TUM: t x y z qx qy qz qw)
//   samples.csv             the whole time series, one row per control step
//   downward_camera.tum     the downward camera's pose per control step
//   diver_following only:  diver.tum (ground truth), track.tum (Kalman estimate, positions),
//                           detections.csv, fig_diver_y.{png,svg} (thesis Figs. 3.8/3.10/3.12),
//                           fig_terrain_z.{png,svg} (Figs. 3.9/3.11/3.13), fig_top_view.{png,svg}
//   terrain_following only: fig_altitude.{png,svg} (robot, terrain and reference z against x),
//                           fig_clearance_error.{png,svg}, fig_solve_time.{png,svg}
//   sequence/               with a `sequence` block: the downward camera rendered along the
//                           flown path as a reefmap sequence (map it with `reefmap map`)

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "reefmap/experiments/simulate/mission_config.h"

namespace reefmap {

struct SimulateOptions {
  bool overwrite = false;        // replace an existing output folder
  bool render_sequence = true;   // honour the config's sequence block
  bool show_progress = false;    // progress bar of the sequence rendering on stderr
};

struct SimulateSummary {
  std::filesystem::path folder;
  std::size_t steps = 0;
  double simulated_s = 0.0;
  double scene_build_s = 0.0;    // scene mesh and acceleration structure
  double mission_wall_s = 0.0;   // the closed loop, sensors included
  double render_ms_per_step = 0.0;  // rendering per control step (all cameras)
  std::size_t sequence_frames = 0;
  double sequence_wall_s = 0.0;
  // (name, value) in report order; the same numbers as metrics.json's "metrics".
  std::vector<std::pair<std::string, double>> metrics;
};

// Throws InputError for impossible missions (no terrain under the path, start below the
// terrain, …) and for an existing `out` without overwrite; nothing is left at `out` then.
SimulateSummary RunSimulation(const MissionConfig& config, const std::filesystem::path& out,
                              const SimulateOptions& options = {});

}  // namespace reefmap
