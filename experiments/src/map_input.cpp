#include "reefmap/experiments/map_input.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "reefmap/datasets/io/association.h"
#include "reefmap/datasets/map_io/map_file.h"
#include "reefmap/eval/geometry/mesh_cloud.h"
#include "reefmap/experiments/generate/observed_surface.h"
#include "reefmap/experiments/segmentation_files.h"

namespace reefmap {
namespace fs = std::filesystem;

namespace {

std::string Metres(double v) {
  char text[64];
  std::snprintf(text, sizeof(text), v >= 0.1 ? "%.1f m" : v >= 0.001 ? "%.3f m" : "%.2g m", v);
  return text;
}

std::string ElementName(MapLabelsOn on) {
  switch (on) {
    case MapLabelsOn::kVertices: return "vertex";
    case MapLabelsOn::kFaces: return "face";
    default: return "point";
  }
}

std::string LabelsOnName(MapLabelsOn on) {
  switch (on) {
    case MapLabelsOn::kNone: return "none";
    case MapLabelsOn::kElements: return "elements";
    case MapLabelsOn::kVertices: return "vertices";
    case MapLabelsOn::kFaces: return "faces";
  }
  return "?";
}

std::string ClassIds(const ClassList& classes) {
  std::string text;
  for (const ClassInfo& c : classes.classes()) {
    text += (text.empty() ? "" : ", ") + std::to_string(c.id) + " " + c.name;
  }
  return text;
}

// The file's raw label values as the sequence's class ids (kUnknownClassId: no class).
std::vector<std::uint16_t> MapLabels(const MapFile& map, const ClassList& classes,
                                     const MapInputOptions& options, InputReport* report) {
  std::optional<SegmentationClassMap> class_map;
  if (!options.class_map.empty()) class_map = SegmentationClassMap::Load(options.class_map, classes);
  std::vector<std::uint16_t> ids(map.labels.size(), kUnknownClassId);
  for (std::size_t i = 0; i < map.labels.size(); ++i) {
    const double raw = map.labels[i];
    std::int32_t index = SegmentationClassMap::kUnmapped;
    if (class_map) {
      index = raw <= 65535.0 ? class_map->IndexOf(static_cast<std::uint32_t>(raw))
                             : SegmentationClassMap::kUnmapped;
    } else if (raw == kUnknownClassId) {
      index = SegmentationClassMap::kIgnore;
    } else if (raw < kUnknownClassId) {
      if (const auto found = classes.IndexOfId(static_cast<std::uint16_t>(raw))) {
        index = static_cast<std::int32_t>(*found);
      }
    }
    if (index == SegmentationClassMap::kIgnore) {
      if (class_map) ++report->num_ignored_labels;
      continue;
    }
    if (index == SegmentationClassMap::kUnmapped) {
      if (options.ignore_unmapped_ids) {
        ++report->num_unmapped_labels;
        continue;
      }
      char value[32];
      std::snprintf(value, sizeof(value), "%.0f", raw);
      const std::string where = map.path.string() + ": " + ElementName(map.labels_on) + " " +
                                std::to_string(i) + " has label " + value;
      if (class_map) {
        throw InputError(where + ", which the class map " + options.class_map.string() +
                         " does not name (add it, map it to ignore, or set ignore_unmapped_ids)");
      }
      throw InputError(where + ", which is not a class id of the sequence (" + ClassIds(classes) +
                       "; 65535 unknown): give a class_map from the file's ids to the "
                       "sequence's class names, or set ignore_unmapped_ids");
    }
    ids[i] = classes[static_cast<std::size_t>(index)].id;
  }
  return ids;
}

// The first camera pose of the sequence's ground truth, for the camera-frame check.
std::optional<SE3d> FirstCameraPose(const SequenceInfo& info) {
  const std::vector<StampedPose> truth = ReadGroundTruthTrajectory(info);
  if (truth.empty()) return std::nullopt;
  const PoseInterpolator interpolator(truth);
  if (const auto pose = interpolator.At(info.first_stamp)) return pose;
  return truth.front().T;
}

}  // namespace

MapInput LoadMapInput(const fs::path& file, const SequenceInfo& info,
                      const EvaluationOptions& scoring, const MapInputOptions& options,
                      const GroundTruthSurface* truth) {
  MapFileOptions read_options;
  read_options.label_field = options.label_field;
  const MapFile map = ReadMapFile(file, read_options);

  MapInput input;
  InputReport& r = input.report;
  r.map_file = fs::absolute(file).lexically_normal().string();
  r.map_format = map.format;
  r.map_kind = ToString(map.kind);
  r.fields_found = map.fields_found;
  r.fields_ignored = map.fields_ignored;
  r.label_field = map.label_field;
  r.labels_on = LabelsOnName(map.labels_on);
  r.class_map = options.class_map.empty() ? "" : fs::absolute(options.class_map).string();
  r.median_distance_m = std::numeric_limits<double>::quiet_NaN();

  std::vector<std::uint16_t> ids;
  if (map.labels_on != MapLabelsOn::kNone) {
    if (info.classes.size() >= 2) {
      ids = MapLabels(map, info.classes, options, &r);
    } else {
      r.warnings.push_back("labels: the sequence has no classes, the file's labels (" +
                           map.label_field + ") are not used");
    }
  } else if (!options.class_map.empty()) {
    r.warnings.push_back("labels: the file has no label field, the class map is not used");
  }

  if (map.kind == MapFileKind::kMesh) {
    MapMesh mesh = map.mesh;
    std::vector<std::uint16_t> triangle_labels;
    if (!ids.empty() && map.labels_on == MapLabelsOn::kVertices) mesh.vertex_labels = ids;
    if (!ids.empty() && map.labels_on == MapLabelsOn::kFaces) triangle_labels = ids;
    MeshSurfaceCloud surface =
        SampleMeshSurface(mesh, triangle_labels, scoring.geometry.sampling, options.seed);
    if (surface.cloud.elements.empty()) {
      throw InputError(file.string() + ": the mesh has no area (every triangle is degenerate)");
    }
    input.cloud = std::move(surface.cloud);
    r.num_file_elements = map.mesh.vertices_W.size();
    r.num_faces = map.mesh.triangles.size();
    r.mesh_area_m2 = surface.area_m2;
    r.mesh_sample_density_per_m2 = surface.density_per_m2;
  } else {
    input.cloud = map.cloud;
    r.num_file_elements = map.cloud.elements.size();
    for (std::size_t i = 0; i < ids.size(); ++i) input.cloud.elements[i].label = ids[i];
    if (map.kind == MapFileKind::kPoints && !map.has_radius && !map.has_area) {
      const double d = MedianNearestNeighbourDistance(input.cloud);
      r.point_area_m2 = d * d;
      for (MapElement& e : input.cloud.elements) e.area_m2 = static_cast<float>(r.point_area_m2);
    }
  }
  r.num_elements = input.cloud.elements.size();
  for (const MapElement& e : input.cloud.elements) r.num_labelled += e.label != kUnknownClassId;

  if (!info.scene_mesh.empty()) {
    const MapFrameCheck check =
        truth ? CheckMapFrame(input.cloud, truth->query(), FirstCameraPose(info))
              : CheckMapFrame(input.cloud, info.scene_mesh, FirstCameraPose(info));
    r.median_distance_m = check.median_distance_m;
    const std::string better =
        check.better_transform.empty()
            ? ""
            : "; after " + check.better_transform + " it is " + Metres(check.better_median_distance_m);
    const double limit = options.max_median_distance_m;
    if (limit > 0.0 && std::isfinite(limit) && check.median_distance_m > limit) {
      throw InputError(file.string() + ": median distance " + Metres(check.median_distance_m) +
                       " from the scene — wrong frame or units?" + better +
                       " (the limit is " + Metres(limit) + ", max_median_distance_m)");
    }
    if (!better.empty()) {
      r.warnings.push_back("frame: median distance " + Metres(check.median_distance_m) +
                           " from the scene" + better + " — wrong frame or units?");
    }
  }
  return input;
}

TrajectoryEstimate LoadTrajectoryInput(const fs::path& file, const SequenceInfo& info,
                                       const EvaluationOptions& scoring, double time_offset_s) {
  if (!fs::is_regular_file(file)) throw InputError(file.string() + ": trajectory file not found");
  TrajectoryEstimate trajectory;
  trajectory.estimate = ReadTumTrajectory(file);
  if (trajectory.estimate.size() < 3) {
    throw InputError(file.string() + ": " + std::to_string(trajectory.estimate.size()) +
                     " poses (the ATE needs at least 3)");
  }
  for (StampedPose& p : trajectory.estimate) p.stamp += time_offset_s;
  trajectory.ground_truth = ReadGroundTruthTrajectory(info);
  if (trajectory.ground_truth.empty()) {
    throw InputError(file.string() + ": the sequence " + info.folder.string() +
                     " has no ground-truth trajectory file to compare it with");
  }
  std::vector<double> est, gt;
  for (const StampedPose& p : trajectory.estimate) est.push_back(p.stamp);
  for (const StampedPose& p : trajectory.ground_truth) gt.push_back(p.stamp);
  const std::size_t matched = AssociateStamps(est, gt, scoring.ate.max_time_difference_s).size();
  if (matched < 3) {
    char text[256];
    std::snprintf(text, sizeof(text),
                  ": %zu of its %zu stamps (%.3f … %.3f s%s) lie within %g s of a ground-truth "
                  "stamp (%.3f … %.3f s): no overlapping stamps — another sequence, or a time "
                  "offset (--time-offset)?",
                  matched, est.size(), est.front() - time_offset_s, est.back() - time_offset_s,
                  time_offset_s != 0.0 ? ", before the offset" : "",
                  scoring.ate.max_time_difference_s, gt.front(), gt.back());
    throw InputError(file.string() + text);
  }
  return trajectory;
}

FileScoring ScoreMapFiles(const MapFiles& files, const fs::path& sequence, const SequenceInfo& info,
                          const ScoringRequest& request) {
  const EvaluationOptions scoring =
      ReadEvaluationOptions(request.evaluation, request.evaluation_source);
  MapInputOptions options = files.options;
  options.seed = request.seed;
  // The scene is read and its distance query built once, for the frame check and the scoring.
  std::optional<GroundTruthSurface> truth;
  if (ScoresTheMap(request, info)) truth.emplace(LoadGroundTruthSurface(sequence, info.scene_mesh));
  const GroundTruthSurface* shared = truth ? &*truth : nullptr;
  MapInput map = LoadMapInput(files.map, info, scoring, options, shared);
  FileScoring out;
  out.report.classes = info.classes;
  out.report.input = std::move(map.report);
  InputReport& input = *out.report.input;
  if (!files.trajectory.empty()) {
    out.trajectory = LoadTrajectoryInput(files.trajectory, info, scoring, files.time_offset_s);
    input.trajectory_file = fs::absolute(files.trajectory).lexically_normal().string();
    input.num_trajectory_poses = out.trajectory.estimate.size();
    input.trajectory_time_offset_s = files.time_offset_s;
  }
  // A map without labels has no semantics to score: mIoU 0 and a class-area error of 100 %
  // would read as a result.
  ScoringRequest scored_request = request;
  if (input.labels_on == "none" && info.classes.size() >= 2) {
    std::vector<std::string> skipped;
    for (const char* group : {"semantics", "class_area"}) {
      const auto at = std::find(scored_request.metrics.begin(), scored_request.metrics.end(), group);
      if (at == scored_request.metrics.end()) continue;
      scored_request.metrics.erase(at);
      skipped.push_back(group);
    }
    if (!skipped.empty()) {
      input.warnings.push_back("labels: the file has no label field; not scored: " + skipped[0] +
                               (skipped.size() > 1 ? " and " + skipped[1] : ""));
    }
  }
  const std::vector<std::string> warnings =
      ScoreMap(map.cloud, out.trajectory, sequence, info, scored_request, &out.report, shared);
  input.warnings.insert(input.warnings.end(), warnings.begin(), warnings.end());
  out.cloud = std::move(map.cloud);
  return out;
}

}  // namespace reefmap
