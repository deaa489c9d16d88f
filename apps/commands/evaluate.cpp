// reefmap evaluate <sequence> --map <file> [--trajectory <tum>] [--config eval.yaml] --out <dir>:
// scores a map (and trajectory) made by any system against a sequence, with the metrics and
// the code path of `reefmap run` (experiments/score_map.h).

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands/commands.h"
#include "reefmap/datasets/io/output_path.h"
#include "reefmap/datasets/io/staged_folder.h"
#include "reefmap/datasets/sequence_reader.h"
#include "reefmap/experiments/command_line_config.h"
#include "reefmap/experiments/experiment_config.h"
#include "reefmap/experiments/map_input.h"

namespace reefmap::cli {
namespace {

struct EvaluateArgs {
  std::string sequence;
  std::string map;
  std::string trajectory;
  std::string config;
  std::string out;
  std::string format = "auto";
  std::string camera;
  std::string label_field;
  std::string class_map;
  bool ignore_unmapped_ids = false;
  std::vector<std::string> metrics;
  std::uint64_t seed = 1;
  double time_offset_s = 0.0;
  std::string alignment;
  double max_median_distance_m = 0.5;
  bool overwrite = false;
};

void PrintSummary(const MetricsReport& r) {
  const InputReport& in = *r.input;
  std::printf("map        %s: %s, %zu %s", in.map_file.c_str(), in.map_format.c_str(),
              in.num_file_elements, in.map_kind == "mesh" ? "vertices" : in.map_kind == "octree" ? "occupied leaves" : "points");
  if (in.map_kind == "mesh") {
    std::printf(", %zu faces, %.3f m² sampled into %zu elements", in.num_faces, in.mesh_area_m2,
                in.num_elements);
  }
  std::printf("\n");
  std::string found, ignored;
  for (const std::string& f : in.fields_found) found += (found.empty() ? "" : " ") + f;
  for (const std::string& f : in.fields_ignored) ignored += (ignored.empty() ? "" : " ") + f;
  std::printf("fields     %s%s%s\n", found.c_str(), ignored.empty() ? "" : "; ignored: ",
              ignored.c_str());
  if (!in.label_field.empty()) {
    std::printf("labels     '%s' on %s%s%s: %zu elements labelled\n", in.label_field.c_str(),
                in.labels_on.c_str(), in.class_map.empty() ? "" : " through ",
                in.class_map.c_str(), in.num_labelled);
  }
  if (std::isfinite(in.median_distance_m)) {
    std::printf("distance   median %.4f m from the scene\n", in.median_distance_m);
  }
  if (r.geometry) {
    std::printf("geometry   accuracy %.4f m (mean)", r.geometry->accuracy_m.mean);
    for (const ThresholdScores& t : r.geometry->thresholds) {
      std::printf("; @%gcm P %.3f C %.3f F %.3f", t.threshold_m * 100, t.precision,
                  t.completeness, t.fscore);
    }
    std::printf("\n");
  }
  if (r.map_semantics) {
    std::printf("semantics  mIoU %.3f (area-weighted), %.3f (per element)\n",
                r.map_semantics->area_weighted.mean_iou, r.map_semantics->per_element.mean_iou);
  }
  if (r.class_area) std::printf("class area mean relative error %.3f\n", r.class_area->mean_relative_error);
  if (r.ate) {
    std::printf("trajectory ATE %.4f m (%s, %zu associated poses)", r.ate->translation_error_m.rmse,
                EnumName(r.ate->alignment), r.ate->num_pairs);
    if (r.rpe) {
      std::printf("; RPE %.4f m, %.3f deg (%zu pairs)", r.rpe->translation_error_m.rmse,
                  r.rpe->rotation_error_deg.rmse, r.rpe->num_pairs);
    }
    std::printf("\n");
  }
}

int RunEvaluate(const EvaluateArgs& a, bool seed_given) {
  // --out --overwrite may never replace or contain what is read.
  for (const std::string* input : {&a.sequence, &a.map, &a.trajectory, &a.config, &a.class_map}) {
    if (!input->empty()) ProtectInputPath(*input);
  }
  const ScoringRequest request =
      ReadScoringRequest({a.config, a.metrics, a.seed, seed_given, a.alignment});
  SequenceReadOptions read_options;
  ParseEnum(a.format, &read_options.format).ThrowIfError();
  read_options.camera_preset = a.camera;
  auto reader = OpenSequence(a.sequence, read_options);
  const SequenceInfo& info = reader->info();

  MapFiles files;
  files.map = a.map;
  files.trajectory = a.trajectory;
  files.time_offset_s = a.time_offset_s;
  files.options.label_field = a.label_field;
  files.options.class_map = a.class_map;
  files.options.ignore_unmapped_ids = a.ignore_unmapped_ids;
  files.options.max_median_distance_m = a.max_median_distance_m;
  StagedFolder out(a.out, a.overwrite);  // before the work: an existing folder fails at once
  const FileScoring scored = ScoreMapFiles(files, a.sequence, info, request);

  YAML::Node resolved;
  resolved["sequence"] = std::filesystem::absolute(a.sequence).string();
  resolved["format"] = EnumName(info.format);
  resolved["map"] = scored.report.input->map_file;
  if (!a.trajectory.empty()) resolved["trajectory"] = scored.report.input->trajectory_file;
  resolved["label_field"] = a.label_field;
  resolved["class_map"] = a.class_map;
  resolved["ignore_unmapped_ids"] = a.ignore_unmapped_ids;
  resolved["time_offset_s"] = a.time_offset_s;
  resolved["max_median_distance_m"] = a.max_median_distance_m;
  resolved["seed"] = request.seed;
  YAML::Node metrics(YAML::NodeType::Sequence);
  for (const std::string& g : request.metrics) metrics.push_back(g);
  resolved["metrics"] = metrics;
  resolved["evaluation"] = request.evaluation;
  std::ofstream(out.path() / "config.resolved.yaml") << YAML::Dump(resolved) << "\n";
  WriteMetricsJson(out.path() / "metrics.json", scored.report);
  {
    std::ofstream log(out.path() / "log.txt");
    for (const std::string& w : scored.report.input->warnings) log << "warning: " << w << "\n";
  }
  out.Commit();

  PrintSummary(scored.report);
  std::printf("written    %s\n", out.final_path().string().c_str());
  for (const std::string& w : scored.report.input->warnings) std::cerr << "warning: " << w << "\n";
  return kExitOk;
}

}  // namespace

void RegisterEvaluateCommand(CLI::App& app, int* exit_code) {
  auto a = std::make_shared<EvaluateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "evaluate", "Score a map (and trajectory) made by any system against a sequence");
  cmd->add_option("sequence", a->sequence, "Sequence folder (reefmap, TUM RGB-D or ICL-NUIM)")
      ->required();
  cmd->add_option("--map", a->map,
                  "Map file: .ply/.pcd points (normals, radius, labels), .ply/.obj/.stl/… mesh, "
                  ".ot/.bt OctoMap")
      ->required();
  cmd->add_option("--trajectory", a->trajectory, "TUM trajectory of the system (stamp tx ty tz qx qy qz qw)");
  cmd->add_option("--config", a->config,
                  "YAML evaluation block (or a run's config.resolved.yaml: its evaluation, metrics, seed)");
  cmd->add_option("--out", a->out, "Output folder (written atomically)")->required();
  cmd->add_option("--format", a->format, "Sequence folder layout")
      ->check(CLI::IsMember(EnumChoices<SequenceFormat>()))
      ->capture_default_str();
  cmd->add_option("--camera", a->camera, "Camera preset or file overriding the intrinsics");
  cmd->add_option("--label-field", a->label_field,
                  "Map property holding labels (default: label, class, class_id, semantic, …)");
  cmd->add_option("--class-map", a->class_map,
                  "YAML mapping the map's label ids to the sequence's class names ({7: sand, 0: ignore})");
  cmd->add_flag("--ignore-unmapped-ids", a->ignore_unmapped_ids,
                "Label ids the class map (or class list) does not name become unknown instead of an error");
  cmd->add_option("--metrics", a->metrics, "Metric groups (default: geometry semantics class_area trajectory)")
      ->check(CLI::IsMember(ScoredMetricGroups()));
  auto* seed = cmd->add_option("--seed", a->seed, "Seed of the surface samples (a run's seed reproduces its scores)")
                   ->capture_default_str();
  cmd->add_option("--time-offset", a->time_offset_s,
                  "Seconds added to the trajectory's stamps (evaluate_ate.py --offset)")
      ->capture_default_str();
  cmd->add_option("--alignment", a->alignment, "ATE alignment, overriding the config's")
      ->check(CLI::IsMember(EnumChoices<TrajectoryAlignment>()));
  cmd->add_option("--max-median-distance", a->max_median_distance_m,
                  "Refuse a map whose median distance to the scene exceeds this, metres (0: no limit)")
      ->capture_default_str();
  cmd->add_flag("--overwrite", a->overwrite, "Replace an existing output folder");
  cmd->callback([a, exit_code, seed] { *exit_code = RunEvaluate(*a, seed->count() > 0); });
}

}  // namespace reefmap::cli
