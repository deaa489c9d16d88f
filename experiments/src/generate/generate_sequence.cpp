#include "reefmap/experiments/generate/generate_sequence.h"

#include <chrono>
#include <fstream>
#include <optional>
#include <random>

#include "reefmap/core/status.h"
#include "reefmap/core/version.h"
#include "reefmap/datasets/mesh_io/ply_mesh.h"
#include "reefmap/datasets/mesh_io/surface_visibility_io.h"
#include "reefmap/datasets/render/renderer.h"
#include "reefmap/datasets/sequence_writer.h"
#include "reefmap/experiments/build_info.h"
#include "reefmap/experiments/generate/observed_surface.h"
#include "reefmap/experiments/interrupt.h"
#include "reefmap/experiments/progress.h"

namespace reefmap {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// Independent, reproducible random streams per purpose from the spec's one seed (SplitMix64).
std::uint64_t StreamSeed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

std::string FrameName(std::size_t index, double stamp) {
  return "frame " + std::to_string(index) + " (stamp " + std::to_string(stamp) + " s)";
}

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  f.flush();
  if (!f) throw InputError(path.string() + ": cannot write (is the disk full?)");
}

}  // namespace

GenerateSummary GenerateSequence(const GeneratorSpec& spec, const fs::path& out,
                                 const GenerateOptions& options) {
  const Clock::time_point start = Clock::now();
  GenerateSummary summary;
  summary.scene = SceneName(spec.scene);
  const Scene scene = BuildScene(spec.scene, spec.seed);
  if (scene.mesh.empty()) throw InputError("scene " + summary.scene + " has no triangles");
  summary.triangles = scene.mesh.num_triangles();
  const Trajectory ground_truth = MakeTrajectory(spec.trajectory);

  RenderOptions render = spec.render;
  render.render_rgb = true;
  render.render_normals = true;  // incidence angles for the depth noise
  render.render_instances = false;
  Renderer renderer(scene.mesh, render);
  SurfaceVisibilityRecorder visibility(scene.mesh, VisibilityOptionsFor(spec.depth_noise));

  ClassList classes = scene.classes;
  if (spec.diver) {
    const Scene diver = BuildDiver(spec.diver->options, spec.seed);
    for (const ClassInfo& c : diver.classes.classes()) {
      if (!classes.ContainsId(c.id)) classes.Add(c);
    }
    renderer.SetDynamicObject(diver.mesh, spec.diver->PoseAt(0.0));
  }
  const std::size_t matrix_size = spec.segmentation_noise.confusion_matrix.size();
  if (matrix_size != 0 && matrix_size != classes.size()) {
    std::string names;
    for (const ClassInfo& c : classes.classes()) names += (names.empty() ? "" : ", ") + c.name;
    throw InputError(spec.file.string() + ": segmentation_noise.confusion_matrix is " +
                     std::to_string(matrix_size) + "×" + std::to_string(matrix_size) + " but the " +
                     "sequence has " + std::to_string(classes.size()) + " classes (" + names + ")");
  }

  std::mt19937_64 depth_rng(StreamSeed(spec.seed, 0));
  std::mt19937_64 segmentation_rng(StreamSeed(spec.seed, 1));
  std::mt19937_64 drift_rng(StreamSeed(spec.seed, 2));
  std::mt19937_64 camera_rng(StreamSeed(spec.seed, 3));
  std::optional<SegmentationNoiseModel> segmentation_noise;
  try {
    segmentation_noise.emplace(classes, spec.segmentation_noise);
  } catch (const InputError& e) {
    throw InputError(spec.file.string() + ": " + e.what());
  }
  Trajectory odometry;
  if (spec.pose_drift) odometry = ApplyPoseDrift(ground_truth, *spec.pose_drift, drift_rng);

  SequenceMetadata meta;
  meta.camera = spec.camera;
  meta.depth_scale = spec.depth_scale;
  meta.classes = classes;
  meta.scene_mesh = kSceneMeshFile;
  meta.provenance = {{"generator", "reefmap generate"},
                     {"reefmap_version", kReefmapVersion},
                     {"reefmap_commit", BuildCommit()},
                     {"spec", spec.file.string()},
                     {"seed", std::to_string(spec.seed)},
                     {"scene", summary.scene},
                     {"visible_surface", kVisibleSurfaceFile},
                     {"resolved_spec", kResolvedSpecFile}};
  SequenceWriterOptions writer_options;
  writer_options.overwrite = options.overwrite;
  SequenceWriter writer(out, meta, writer_options);
  WritePlyMesh(scene, writer.staging_folder() / kSceneMeshFile);

  ProgressBar progress("generate " + summary.scene, ground_truth.size(), options.show_progress);
  const Clock::time_point frames_start = Clock::now();
  double render_ms = 0.0;
  for (std::size_t i = 0; i < ground_truth.size(); ++i) {
    ThrowIfInterrupted("while rendering frame " + std::to_string(i) + " of " + out.string());
    const StampedPose& pose = ground_truth[i];
    if (spec.diver) renderer.SetDynamicObjectPose(spec.diver->PoseAt(pose.stamp - ground_truth[0].stamp));
    RenderedFrame rendered;
    Frame frame;
    try {
      rendered = renderer.Render(spec.camera, pose.T);
      visibility.AddFrame(spec.camera, pose.T, rendered.depth_m);
      frame.depth_m = ApplyDepthNoise(rendered.depth_m, rendered.normals_C, spec.camera,
                                      spec.depth_noise, depth_rng);
      frame.labels = segmentation_noise->Apply(rendered.labels, segmentation_rng);
      frame.rgb = ApplyCameraNoise(rendered.rgb, spec.camera, spec.camera_noise, camera_rng);
    } catch (const InputError& e) {
      throw InputError(FrameName(i, pose.stamp) + ": " + e.what());
    }
    render_ms += rendered.stats.time_ms;
    frame.index = i;
    frame.stamp = pose.stamp;
    frame.gt_labels = rendered.labels;
    frame.has_pose = true;
    if (spec.pose_drift) {
      frame.T_W_C = odometry[i].T;
      frame.T_W_C_gt = pose.T;
    } else {
      frame.T_W_C = pose.T;
    }
    writer.Write(frame);
    progress.Advance();
  }
  const double frames_s = Seconds(frames_start);

  const SurfaceVisibility visible = visibility.Result();
  for (std::size_t t = 0; t < visible.num_triangles(); ++t) {
    if (!visible.AnyVisible(t)) continue;
    ++summary.observed_triangles;
    summary.visible_area_m2 += scene.mesh.TriangleArea(t) * visible.VisibleFraction(t);
  }
  if (summary.observed_triangles == 0) {
    throw InputError(spec.file.string() + ": the camera saw no part of the scene within the depth "
                     "range [" + std::to_string(spec.depth_noise.min_depth_m) + ", " +
                     std::to_string(spec.depth_noise.max_depth_m) + "] m in any frame (check the "
                     "trajectory and depth_noise)");
  }
  WriteSurfaceVisibility(visible, scene.mesh, writer.staging_folder() / kVisibleSurfaceFile);
  YAML::Emitter emitter;
  emitter.SetSeqFormat(YAML::Flow);
  emitter.SetDoublePrecision(15);  // round-trips every value a user can type, and stays readable
  emitter << spec.resolved;
  WriteText(writer.staging_folder() / kResolvedSpecFile, std::string(emitter.c_str()) + "\n");

  const SequenceWriteSummary written = writer.Commit();
  summary.folder = written.folder;
  summary.frames = written.frames;
  summary.depth_pixels_clipped = written.depth_pixels_clipped;
  if (summary.frames > 0) {
    summary.render_ms_per_frame = render_ms / static_cast<double>(summary.frames);
    summary.ms_per_frame = 1000.0 * frames_s / static_cast<double>(summary.frames);
  }
  summary.total_s = Seconds(start);
  return summary;
}

}  // namespace reefmap
