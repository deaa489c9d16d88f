#include "reefmap/experiments/simulate/simulate.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <iomanip>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>

#include "reefmap/core/status.h"
#include "reefmap/datasets/io/staged_folder.h"
#include "reefmap/datasets/io/tum_files.h"
#include "reefmap/datasets/io/yaml_load.h"
#include "reefmap/datasets/scenes/scene_registry.h"
#include "reefmap/eval/plot/heat_map.h"
#include "reefmap/eval/plot/plot.h"
#include "reefmap/experiments/generate/generate_sequence.h"
#include "reefmap/experiments/generate/generator_spec.h"
#include "reefmap/experiments/interrupt.h"

namespace reefmap {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Before every control step: stop with InterruptedError when the user asked to (the staged
// output folder is removed as it unwinds).
std::function<void(std::size_t)> StopCheck(const MissionConfig& c) {
  return [name = c.name](std::size_t step) {
    ThrowIfInterrupted("at control step " + std::to_string(step) + " of mission " + name);
  };
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Csv(double v) {
  if (!std::isfinite(v)) return "nan";
  std::ostringstream s;
  s << std::setprecision(9) << v;
  return s.str();
}

void WriteText(const fs::path& file, const std::string& text) { WriteFileAtomically(file, text); }

void WriteYaml(const fs::path& file, const YAML::Node& node) {
  YAML::Emitter e;
  e << node;
  WriteText(file, std::string(e.c_str()) + "\n");
}

// A position-only track as TUM lines (identity orientation).
std::vector<StampedPose> PositionsAsPoses(const std::vector<double>& t,
                                          const std::vector<Eigen::Vector3d>& p) {
  std::vector<StampedPose> out(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    out[i].stamp = t[i];
    out[i].T = MakeSE3(Eigen::Matrix3d::Identity(), p[i]);
  }
  return out;
}

void WritePlot(const LinePlot& plot, const fs::path& stem) {
  WriteLinePlot(plot, stem.string() + ".png");
  WriteLinePlot(plot, stem.string() + ".svg");
}

PlotSeries Series(std::string label, std::vector<double> x, std::vector<double> y,
                  bool markers = false) {
  PlotSeries s;
  s.label = std::move(label);
  s.x = std::move(x);
  s.y = std::move(y);
  s.markers = markers;
  return s;
}

// The closed loop's size and wall time, from its start.
void RecordLoop(Clock::time_point start, std::size_t steps, double period_s,
                const RenderedMissionSensors& sensors, SimulateSummary* summary) {
  summary->mission_wall_s = SecondsSince(start);
  summary->steps = steps;
  summary->simulated_s = static_cast<double>(steps) * period_s;
  summary->render_ms_per_step = steps == 0 ? 0.0 : sensors.render_ms() / static_cast<double>(steps);
}

std::vector<StampedPose> CameraPath(const std::vector<StampedPose>& body_poses, const SE3d& T_B_C) {
  std::vector<StampedPose> path;
  path.reserve(body_poses.size());
  for (const StampedPose& p : body_poses) path.push_back({p.stamp, p.T * T_B_C});
  return path;
}

// Renders the sequence's camera (downward or forward) along the flown path into
// <staging>/sequence; a diver mission's diver swims along its recorded diver.tum.
void RenderSequence(const MissionConfig& c, const std::vector<StampedPose>& body_poses,
                    const fs::path& staging, const fs::path& final_folder,
                    const SimulateOptions& options, SimulateSummary* summary) {
  const auto start = Clock::now();
  const bool forward = c.sequence->view == SequenceView::kForward;
  const SensorRig& rig = c.sensors.rig;
  const std::vector<StampedPose> camera_poses =
      CameraPath(body_poses, forward ? rig.T_B_Cf : rig.T_B_Cd);
  const int every = std::max(1, static_cast<int>(std::lround(ControlRateHz(c) / c.sequence->rate_hz)));
  std::vector<StampedPose> frames;
  for (std::size_t i = 0; i < camera_poses.size(); i += every) frames.push_back(camera_poses[i]);
  const fs::path tum = staging / "sequence_camera.tum";
  WriteTumTrajectory(tum, frames);

  YAML::Node spec = YAML::Clone(c.sequence->generator);
  spec["scene"] = c.scene_name;
  spec["scene_options"] = c.scene_options;
  spec["seed"] = c.seed;
  spec["trajectory"]["type"] = "tum_file";
  spec["trajectory"]["file"] = tum.string();
  if (c.kind == MissionKind::kDiverFollowing) {
    spec["diver"] = YAML::Clone(c.resolved["diver_mesh"]);
    spec["diver"]["path_file"] = (staging / "diver.tum").string();
  }
  if (!spec["camera"] && !spec["camera_preset"]) {
    const PinholeCamera& cam = forward ? rig.forward_camera : rig.downward_camera;
    spec["camera"]["fx"] = cam.fx;
    spec["camera"]["fy"] = cam.fy;
    spec["camera"]["cx"] = cam.cx;
    spec["camera"]["cy"] = cam.cy;
    spec["camera"]["width"] = cam.width;
    spec["camera"]["height"] = cam.height;
  }
  const GeneratorSpec g = ParseGeneratorSpec(spec, c.file, c.seed);
  GenerateOptions go;
  go.show_progress = options.show_progress;
  const GenerateSummary s = GenerateSequence(g, staging / "sequence", go);
  // The spec names the camera path in the staging folder; after the commit it lives beside
  // sequence/ in the output folder.
  const fs::path resolved_spec = staging / "sequence" / kResolvedSpecFile;
  YAML::Node r = LoadYamlFileStrict(resolved_spec);
  r["trajectory"]["file"] = (final_folder / "sequence_camera.tum").string();
  if (r["diver"]) r["diver"]["path_file"] = (final_folder / "diver.tum").string();
  WriteYaml(resolved_spec, r);
  summary->sequence_frames = s.frames;
  summary->sequence_wall_s = SecondsSince(start);
}

void RunDiver(const MissionConfig& c, const fs::path& dir, SimulateSummary* summary,
              std::vector<StampedPose>* body_poses) {
  const auto build_start = Clock::now();
  const Scene scene = BuildScene(c.scene, c.seed);
  const Scene diver = BuildDiver(c.diver_mesh, c.seed);
  RenderedMissionSensors sensors(scene.mesh, &diver.mesh, c.sensors, c.seed);
  summary->scene_build_s = SecondsSince(build_start);
  std::mt19937_64 rng(c.seed * 0x9E3779B97F4A7C15ull + 1);
  DiverMissionOptions o = c.diver_mission;
  o.before_step = StopCheck(c);
  const auto start = Clock::now();
  const DiverMissionResult r = RunDiverMission(o, sensors.Terrain(), &sensors, &rng);
  RecordLoop(start, r.samples.size(), o.dt_s, sensors, summary);

  const DiverMissionMetrics& m = r.metrics;
  summary->metrics = {{"altitude_rmse_m", m.altitude_rmse_m},
                      {"altitude_max_error_m", m.altitude_max_error_m},
                      {"following_distance_rmse_m", m.following_distance_rmse_m},
                      {"diver_in_view_fraction", m.diver_in_view_fraction},
                      {"tracker_rmse_m", m.tracker_rmse_m},
                      {"detections", static_cast<double>(m.detections)},
                      {"false_positives", static_cast<double>(m.false_positives)},
                      {"steps", static_cast<double>(m.steps)},
                      {"metric_steps", static_cast<double>(m.metric_steps)}};

  std::vector<StampedPose> diver_gt;
  std::vector<double> t, track_t;
  std::vector<Eigen::Vector3d> track;
  std::ostringstream samples, detections;
  samples << "t_s,robot_x_m,robot_y_m,robot_z_m,diver_x_m,diver_y_m,diver_z_m,terrain_z_m,"
             "map_z_m,diver_visible,track_valid,track_x_m,track_y_m,track_z_m,target_x_m,"
             "target_y_m,target_z_m,thrust_N\n";
  detections << "t_s,detected,false_positive,has_measurement,diver_pixels,x_min,y_min,x_max,"
                "y_max,num_points,x_m,y_m,z_m\n";
  for (const DiverMissionSample& s : r.samples) {
    diver_gt.push_back({s.t_s, s.T_W_D});
    body_poses->push_back({s.t_s, s.T_W_B});
    t.push_back(s.t_s);
    if (s.track_valid) {
      track_t.push_back(s.t_s);
      track.push_back(s.track_W);
    }
    const Eigen::Vector3d p = s.T_W_B.translation(), d = s.T_W_D.translation();
    samples << Csv(s.t_s) << ',' << Csv(p.x()) << ',' << Csv(p.y()) << ',' << Csv(p.z()) << ','
            << Csv(d.x()) << ',' << Csv(d.y()) << ',' << Csv(d.z()) << ','
            << Csv(s.terrain_under_robot_m) << ',' << Csv(s.map_height_under_robot_m) << ','
            << int(s.diver_visible) << ',' << int(s.track_valid) << ',' << Csv(s.track_W.x())
            << ',' << Csv(s.track_W.y()) << ',' << Csv(s.track_W.z()) << ','
            << Csv(s.target_W.x()) << ',' << Csv(s.target_W.y()) << ',' << Csv(s.target_W.z())
            << ',' << Csv(s.thrust_N) << '\n';
    const DiverDetection& det = s.detection;
    if (det.detected) {
      detections << Csv(s.t_s) << ",1," << int(det.false_positive) << ','
                 << int(det.has_measurement) << ',' << det.diver_pixels << ',' << det.box.x_min
                 << ',' << det.box.y_min << ',' << det.box.x_max << ',' << det.box.y_max << ','
                 << det.num_points << ',' << Csv(det.p_W.x()) << ',' << Csv(det.p_W.y()) << ','
                 << Csv(det.p_W.z()) << '\n';
    }
  }
  WriteTumTrajectory(dir / "robot.tum", *body_poses);
  WriteTumTrajectory(dir / "diver.tum", diver_gt);
  WriteTumTrajectory(dir / "track.tum", PositionsAsPoses(track_t, track));
  WriteText(dir / "samples.csv", samples.str());
  WriteText(dir / "detections.csv", detections.str());

  // Thesis Figs. 3.8 / 3.10 / 3.12: the diver's and the robot's y during the mission.
  auto column = [&](auto get) {
    std::vector<double> v;
    for (const DiverMissionSample& s : r.samples) v.push_back(get(s));
    return v;
  };
  std::vector<double> detected_t, detected_y;
  for (const DiverMissionSample& s : r.samples) {
    if (s.detection.has_measurement) {
      detected_t.push_back(s.t_s);
      detected_y.push_back(s.detection.p_W.y());
    }
  }
  LinePlot fig_y;
  fig_y.title = "Diver following: y of diver and robot (" + c.name + ")";
  fig_y.x_label = "time [s]";
  fig_y.y_label = "y [m]";
  // Measurements first, so that the lines are drawn over their markers.
  if (!detected_t.empty()) fig_y.series.push_back(Series("measurement", detected_t, detected_y, true));
  fig_y.series.push_back(Series("diver", t, column([](auto& s) { return s.T_W_D.translation().y(); })));
  fig_y.series.push_back(Series("track", t, column([](auto& s) {
                                  return s.track_valid ? s.track_W.y() : kNaN;
                                })));
  fig_y.series.push_back(Series("robot", t, column([](auto& s) { return s.T_W_B.translation().y(); })));
  WritePlot(fig_y, dir / "fig_diver_y");

  // Figs. 3.9 / 3.11 / 3.13: the robot's z against the terrain under it.
  const double keep = o.trajectory.terrain_distance_m;
  LinePlot fig_z;
  fig_z.title = "Terrain following: robot z and terrain z (" + c.name + ")";
  fig_z.x_label = "time [s]";
  fig_z.y_label = "z [m]";
  fig_z.series.push_back(Series("robot", t, column([](auto& s) { return s.T_W_B.translation().z(); })));
  fig_z.series.push_back(Series("terrain", t, column([](auto& s) { return s.terrain_under_robot_m; })));
  fig_z.series.push_back(Series("terrain + " + Csv(keep) + " m", t,
                                column([keep](auto& s) { return s.terrain_under_robot_m + keep; })));
  fig_z.series.push_back(Series("elevation map", t,
                                column([](auto& s) { return s.map_height_under_robot_m; })));
  WritePlot(fig_z, dir / "fig_terrain_z");

  LinePlot top;
  top.title = "Top view (" + c.name + ")";
  top.x_label = "x [m]";
  top.y_label = "y [m]";
  top.equal_axes = true;
  top.series.push_back(Series("diver", column([](auto& s) { return s.T_W_D.translation().x(); }),
                              column([](auto& s) { return s.T_W_D.translation().y(); })));
  top.series.push_back(Series("robot", column([](auto& s) { return s.T_W_B.translation().x(); }),
                              column([](auto& s) { return s.T_W_B.translation().y(); })));
  WritePlot(top, dir / "fig_top_view");

  // Thesis Fig. 3.5: the robot-centric elevation map at the end, with the robot's recent path.
  const ElevationGrid& g = r.elevation_map;
  if (std::any_of(g.height_m.begin(), g.height_m.end(), [](double h) { return std::isfinite(h); })) {
    HeatMapPlot map;
    map.frame.title = "Elevation map at t = " + Csv(r.samples.empty() ? 0.0 : r.samples.back().t_s) +
                      " s (" + c.name + ")";
    map.frame.x_label = "x [m]";
    map.frame.y_label = "y [m]";
    map.frame.width_px = 800;
    map.frame.height_px = 640;
    map.value_label = "z [m]";
    map.cols = map.rows = g.cells_per_side;
    map.x_min = g.x_min_m;
    map.y_min = g.y_min_m;
    map.cell_size = g.resolution_m;
    map.values = g.height_m;
    const double extent = g.cells_per_side * g.resolution_m;
    std::vector<double> px, py;
    for (const DiverMissionSample& s : r.samples) {
      const Eigen::Vector3d p = s.T_W_B.translation();
      const bool inside = p.x() >= g.x_min_m && p.x() <= g.x_min_m + extent &&
                          p.y() >= g.y_min_m && p.y() <= g.y_min_m + extent;
      px.push_back(inside ? p.x() : kNaN);
      py.push_back(inside ? p.y() : kNaN);
    }
    map.frame.series.push_back(Series("robot path", px, py));
    WriteHeatMap(map, dir / "fig_elevation_map.png");
    WriteHeatMap(map, dir / "fig_elevation_map.svg");
  }
}

void RunTerrain(const MissionConfig& c, const fs::path& dir, SimulateSummary* summary,
                std::vector<StampedPose>* body_poses) {
  const auto build_start = Clock::now();
  const Scene scene = BuildScene(c.scene, c.seed);
  RenderedMissionSensors sensors(scene.mesh, nullptr, c.sensors, c.seed);
  summary->scene_build_s = SecondsSince(build_start);
  TerrainFollowingMissionOptions o = c.terrain_mission;
  o.before_step = StopCheck(c);
  const auto start = Clock::now();
  const TerrainFollowingResult r = RunTerrainFollowingMission(o, sensors.Terrain(), &sensors);
  RecordLoop(start, r.samples.size(), o.control_period_s, sensors, summary);
  const TerrainFollowingMetrics& m = r.metrics;
  summary->metrics = {{"clearance_rmse_m", m.clearance_rmse_m},
                      {"clearance_max_error_m", m.clearance_max_error_m},
                      {"median_solve_time_ms", 1e3 * m.median_solve_time_s},
                      {"max_solve_time_ms", 1e3 * m.max_solve_time_s},
                      {"mean_iterations", m.mean_iterations},
                      {"steps", static_cast<double>(m.steps)}};

  std::vector<double> t, x, z, terrain, reference, error, solve_ms;
  std::ostringstream samples;
  samples << "t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,roll_rad,pitch_rad,yaw_rad,roll_cmd_rad,"
             "pitch_cmd_rad,thrust_cmd_N,terrain_z_m,reference_z_m,solve_ms,iterations\n";
  for (const TerrainFollowingSample& s : r.samples) {
    const SE3d T_W_B = MultirotorPose(s.x);
    body_poses->push_back({s.t_s, T_W_B});
    t.push_back(s.t_s);
    x.push_back(s.x[0]);
    z.push_back(s.x[2]);
    terrain.push_back(s.terrain_height_m);
    reference.push_back(s.reference_z_m);
    error.push_back(s.x[2] - s.terrain_height_m - o.reference.clearance_m);
    solve_ms.push_back(1e3 * s.solve_time_s);
    samples << Csv(s.t_s);
    for (int i = 0; i < 9; ++i) samples << ',' << Csv(s.x[i]);
    for (int i = 0; i < 3; ++i) samples << ',' << Csv(s.u[i]);
    samples << ',' << Csv(s.terrain_height_m) << ',' << Csv(s.reference_z_m) << ','
            << Csv(1e3 * s.solve_time_s) << ',' << s.iterations << '\n';
  }
  WriteTumTrajectory(dir / "robot.tum", *body_poses);
  WriteText(dir / "samples.csv", samples.str());

  LinePlot alt;
  alt.title = "Terrain following with NMPC (" + c.name + ")";
  alt.x_label = "x [m]";
  alt.y_label = "z [m]";
  alt.series.push_back(Series("robot", x, z));
  alt.series.push_back(Series("reference", x, reference));
  alt.series.push_back(Series("terrain", x, terrain));
  WritePlot(alt, dir / "fig_altitude");
  LinePlot err;
  err.title = "Clearance error (z - terrain - " + Csv(o.reference.clearance_m) + " m)";
  err.x_label = "time [s]";
  err.y_label = "error [m]";
  err.series.push_back(Series("clearance error", t, error));
  WritePlot(err, dir / "fig_clearance_error");
  LinePlot solve;
  solve.title = "NMPC solve time per control step (N = " + std::to_string(o.nmpc.horizon_steps) + ")";
  solve.x_label = "time [s]";
  solve.y_label = "solve time [ms]";
  solve.y_from_zero = true;
  solve.series.push_back(Series("solve time", t, solve_ms));
  WritePlot(solve, dir / "fig_solve_time");
}

void WriteMetrics(const MissionConfig& c, const SimulateSummary& s, const fs::path& file) {
  nlohmann::json j;
  j["mission"] = EnumName(c.kind);
  j["config"] = c.name;
  j["seed"] = c.seed;
  for (const auto& [name, value] : s.metrics) {
    if (std::isfinite(value)) {
      j["metrics"][name] = value;
    } else {
      j["metrics"][name] = nullptr;
    }
  }
  j["timing"]["steps"] = s.steps;
  j["timing"]["simulated_s"] = s.simulated_s;
  j["timing"]["scene_build_s"] = s.scene_build_s;
  j["timing"]["mission_wall_s"] = s.mission_wall_s;
  j["timing"]["render_ms_per_step"] = s.render_ms_per_step;
  j["timing"]["sequence_frames"] = s.sequence_frames;
  j["timing"]["sequence_wall_s"] = s.sequence_wall_s;
  WriteText(file, j.dump(2) + "\n");
}

SimulateSummary RunSimulationOrThrow(const MissionConfig& config, const fs::path& out,
                                     const SimulateOptions& options) {
  StagedFolder staged(out, options.overwrite);
  const fs::path& dir = staged.path();
  SimulateSummary summary;
  WriteYaml(dir / "config.resolved.yaml", config.resolved);
  std::vector<StampedPose> body_poses;  // T_W_B at every control step
  if (config.kind == MissionKind::kDiverFollowing) {
    RunDiver(config, dir, &summary, &body_poses);
  } else {
    RunTerrain(config, dir, &summary, &body_poses);
  }
  WriteTumTrajectory(dir / "downward_camera.tum", CameraPath(body_poses, config.sensors.rig.T_B_Cd));
  if (config.sequence && options.render_sequence) {
    RenderSequence(config, body_poses, dir, staged.final_path(), options,
                   &summary);
  }
  WriteMetrics(config, summary, dir / "metrics.json");
  staged.Commit();
  summary.folder = staged.final_path();
  return summary;
}

}  // namespace

SimulateSummary RunSimulation(const MissionConfig& config, const fs::path& out,
                              const SimulateOptions& options) {
  try {
    return RunSimulationOrThrow(config, out, options);
  } catch (const InputError& e) {
    throw InputError(config.file.string() + ": " + e.what());
  }
}

}  // namespace reefmap
