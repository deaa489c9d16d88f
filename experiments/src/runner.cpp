#include "reefmap/experiments/runner.h"

#include <algorithm>
#include <cstdio>
#include <chrono>
#include <fstream>
#include <sstream>

#include "reefmap/datasets/map_io/ply_io.h"
#include "reefmap/datasets/sequence_reader.h"
#include "reefmap/eval/geometry/geometry_metrics.h"
#include "reefmap/eval/geometry/ground_truth_surface.h"
#include "reefmap/eval/report/metrics_report.h"
#include "reefmap/eval/runtime/runtime_metrics.h"
#include "reefmap/eval/semantics/class_area.h"
#include "reefmap/eval/semantics/frame_segmentation.h"
#include "reefmap/eval/semantics/fusion_gain.h"
#include "reefmap/eval/semantics/map_semantics.h"
#include "reefmap/eval/table/metric_columns.h"
#include "reefmap/experiments/evaluation_options.h"
#include "reefmap/eval/trajectory/trajectory_metrics.h"
#include "reefmap/experiments/generate/observed_surface.h"
#include "reefmap/experiments/interrupt.h"
#include "reefmap/experiments/preflight.h"
#include "reefmap/experiments/map_outputs.h"
#include "reefmap/experiments/map_sequence.h"
#include "reefmap/experiments/mapper_registry.h"
#include "reefmap/experiments/map_input.h"
#include "reefmap/experiments/score_map.h"
#include "reefmap/experiments/segmentation_source.h"


// Executing one run: mapping it (ExecuteRun) or scoring another system's files
// (ExecuteExternalRun), into its staged run folder. The sweep over a config's runs is
// runner_sweep.cpp's, the results table over run folders runner_table.cpp's.

namespace reefmap {
namespace fs = std::filesystem;

namespace {

bool Wants(const RunSpec& run, const std::string& group) {
  return std::find(run.metrics.begin(), run.metrics.end(), group) != run.metrics.end();
}

ScoringRequest ScoringOf(const RunSpec& run) {
  ScoringRequest request;
  request.metrics = run.metrics;
  request.evaluation = run.evaluation;
  request.seed = run.seed;
  return request;
}

// A pose-graph mapper's keyframes after its last optimisation (the poses trajectory.tum is
// written from), against the sequence's ground-truth file as it holds it
// (associated by stamp, as the TUM tools and an external trajectory are), so that re-scoring
// the files gives the same numbers; a sequence without that file: the keyframes' own ground
// truth. Mappers without a keyframe graph have none (Mapper::KeyframeTrajectory is empty): they
// map with the input poses, whose error /ate_input is.
TrajectoryEstimate KeyframeTrajectory(const Mapper& mapper, const SequenceInfo& info) {
  TrajectoryEstimate trajectory;
  for (const KeyframePose& k : mapper.KeyframeTrajectory()) {
    if (!k.T_W_K_gt) continue;
    trajectory.estimate.push_back({k.stamp, k.T_W_K});
    trajectory.ground_truth.push_back({k.stamp, *k.T_W_K_gt});
  }
  if (!trajectory.estimate.empty()) {
    std::vector<StampedPose> file_truth = ReadGroundTruthTrajectory(info);
    if (!file_truth.empty()) trajectory.ground_truth = std::move(file_truth);
  }
  return trajectory;
}

// The class of interest of a binary map, whose fusion gain is scored on {rest, interest}.
std::optional<std::uint16_t> BinaryClassOfInterest(const YAML::Node& semantics,
                                                   const ClassList& classes) {
  const std::optional<std::size_t> index = BinaryClassIndex(semantics, classes.size());
  if (!index) return std::nullopt;
  return classes[*index].id;
}

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  out.flush();
  if (!out) throw InputError(path.string() + ": write failed");
}

// The metric groups of `groups` that the run asks for, as "a, b and c" (empty: none).
std::string RequestedGroups(const RunSpec& run, const std::vector<std::string>& groups) {
  std::vector<std::string> wanted;
  for (const std::string& g : groups) {
    if (Wants(run, g)) wanted.push_back(g);
  }
  std::string text;
  for (std::size_t i = 0; i < wanted.size(); ++i) {
    text += (i == 0 ? "" : i + 1 == wanted.size() ? " and " : ", ") + wanted[i];
  }
  return text;
}

// What a run cannot score on this sequence and why, one line each (log.txt; `reefmap run`
// prints each line once).
std::vector<std::string> RunNotes(const RunSpec& run, const SequenceInfo& info) {
  std::vector<std::string> notes;
  if (const std::string note = GeometryOnlyNote(info.classes); !note.empty()) {
    const std::string skipped = RequestedGroups(run, {"semantics", "class_area"});
    notes.push_back(note + (skipped.empty() ? "" : "; not scored: " + skipped));
  }
  const std::string need_mesh = RequestedGroups(run, {"geometry", "semantics", "class_area"});
  if (info.scene_mesh.empty() && !need_mesh.empty()) {
    notes.push_back("the sequence has no scene mesh; not scored: " + need_mesh);
  }
  return notes;
}

// The sequence of a run, read as its dataset says.
std::unique_ptr<SequenceReader> OpenRunSequence(const RunSpec& run, const fs::path& sequence) {
  return OpenSequence(sequence, DatasetReadOptions(run.dataset));
}

}  // namespace

void ExecuteRun(const RunSpec& run, const fs::path& sequence, const fs::path& runs_root,
                bool replace_existing, std::vector<std::string>* notes_out, int threads,
                bool alone_in_process) {
  const auto start = std::chrono::steady_clock::now();
  // The peak resident set is the process's: it is this run's only when the run is alone, and
  // then only once the peaks of earlier runs are forgotten.
  const bool measure_peak_rss = alone_in_process && ResetPeakRss();
  auto reader = OpenRunSequence(run, sequence);
  const SequenceInfo& info = reader->info();
  const OptionsSource source{run.dataset.generate.empty() ? sequence : run.dataset.generate,
                             "methods[" + run.method.name + "]."};
  CreatedMapper created = CreateMapper(run.method.mapper, run.method.options, run.method.semantics,
                                       source, MapperContext{info.camera, info.classes, run.seed});

  RunStaging staging(runs_root, run, replace_existing);
  YAML::Node resolved = run.Resolved();
  resolved["dataset"]["sequence_folder"] = sequence.string();
  resolved["dataset"]["pose_source"] = EnumName(run.dataset.pose_source);
  resolved["method"]["options"] = created.resolved["options"];
  resolved["method"]["semantics"] = created.resolved["semantics"];
  YAML::Node resolved_segmentation;
  const SegmentationSourceOptions segmentation_source =
      ReadSegmentationSource(run.method.segmentation, source, info.classes, &resolved_segmentation);
  resolved["method"]["segmentation"] = resolved_segmentation;
  WriteText(staging.folder() / "config.resolved.yaml", YAML::Dump(resolved) + "\n");

  FrameSegmentationEvaluator segmentation(info.classes);
  const bool has_input_labels = segmentation_source.source == SegmentationSource::kSequence
                                    ? info.has_labels
                                    : segmentation_source.source != SegmentationSource::kNone;
  const bool evaluate_segmentation = Wants(run, "semantics") && has_input_labels &&
                                     info.has_gt_labels && info.classes.size() >= 2;
  const EvaluationOptions scoring = ReadEvaluationOptions(run.evaluation, "evaluation");
  std::optional<FusionGainEvaluator> fusion;
  if (evaluate_segmentation) {
    const std::size_t frames = run.dataset.max_frames > 0
                                   ? std::min(run.dataset.max_frames, info.num_frames)
                                   : info.num_frames;
    fusion.emplace(info.classes, info.camera, frames,
                   BinaryClassOfInterest(created.resolved["semantics"], info.classes), scoring.fusion);
  }
  MapSequenceOptions map_options;
  map_options.max_frames = run.dataset.max_frames;
  map_options.show_progress = false;
  map_options.prepare_frame = [&](Frame* f) { return ApplySegmentationSource(segmentation_source, f); };
  // The poses every mapper of the dataset is given, and the exact ones beside them (the
  // frame's own pose when the pose source is ground truth).
  std::vector<StampedPose> input_truth, input_estimate;
  map_options.on_frame = [&](const Frame& f) {
    if (evaluate_segmentation) {
      segmentation.Add(f);
      fusion->Add(f);
    }
    input_estimate.push_back({f.stamp, f.T_W_C});
    input_truth.push_back({f.stamp, f.T_W_C_gt ? *f.T_W_C_gt : f.T_W_C});
  };
  const MapSequenceResult result = MapSequence(*reader, *created.mapper, map_options);
  CheckFramePolicy(result, run.dataset.allow_bad_frames).WithContext(sequence.string() + ": ").ThrowIfError();

  // Scoring a large map takes seconds: a stop requested meanwhile is honoured between stages.
  const auto stop_point = [&](const char* before) {
    ThrowIfInterrupted("before " + std::string(before) + " of " + run.RelativeFolder().generic_string());
  };
  stop_point("scoring");
  MetricsReport report;
  report.classes = info.classes;
  std::vector<StageTimings> timings;
  for (const FrameRecord& f : result.frames) timings.push_back(f.timings);
  if (Wants(run, "runtime") || Wants(run, "memory")) {
    report.runtime = SummariseRuntime(timings, created.mapper->Stats(),
                                      measure_peak_rss ? ReadPeakRssBytes() : -1);
  }
  const auto evaluation_start = std::chrono::steady_clock::now();
  const MapCloud cloud = created.mapper->ExportCloud();
  CheckMapNotEmpty(cloud);
  const TrajectoryEstimate keyframes = KeyframeTrajectory(*created.mapper, info);
  // Scored as trajectory.tum holds them (each pose through its quaternion), so that re-scoring
  // the file gives the same numbers.
  TrajectoryEstimate scored_keyframes = keyframes;
  for (StampedPose& p : scored_keyframes.estimate) p.T = FromTum(ToTum(p.T));
  stop_point("the map metrics");
  const std::vector<std::string> warnings =
      ScoreMap(cloud, scored_keyframes, sequence, info, ScoringOf(run), &report);
  if (evaluate_segmentation) {
    stop_point("the fusion gain");
    report.frame_segmentation = segmentation.Result();
    report.fusion = fusion->Evaluate(cloud);
  }
  // /ate_input: the poses the mapper was given against ground truth (every integrated frame).
  if (Wants(run, "trajectory") && input_estimate.size() >= 3) {
    report.ate_input = ComputeAte(input_truth, input_estimate, AteOptions{});
  }
  const double evaluation_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - evaluation_start).count();

  stop_point("writing the outputs");
  WriteMetricsJson(staging.folder() / "metrics.json", report);
  WriteTimingsCsv(staging.folder() / "timings.csv", timings);
  if (!keyframes.estimate.empty()) {
    WriteTumTrajectory(staging.folder() / "trajectory.tum", keyframes.estimate, true);
  }
  MapOutputOptions outputs;
  outputs.pcd = false;
  outputs.mesh = false;
  WriteMapOutputs(*created.mapper, info.classes, staging.folder(), outputs);
  std::ostringstream log;
  log << "sequence " << sequence.string() << "\nframes integrated " << result.frames.size()
      << ", bad " << result.bad_frames << ", rejected " << result.rejected_frames << "\nwall time "
      << result.wall_time_s << " s\nevaluation time " << evaluation_s << " s\n";
  std::vector<std::string> notes = RunNotes(run, info);
  if (!measure_peak_rss && (Wants(run, "runtime") || Wants(run, "memory"))) {
    notes.push_back(alone_in_process
                        ? "peak RSS not measured: this system cannot reset a process's peak"
                        : "peak RSS not measured: runs shared one process (--jobs > 1); run "
                          "with --jobs 1, or one shard per process, to measure it");
  }
  for (const std::string& n : notes) log << "note: " << n << "\n";
  for (const std::string& w : warnings) log << "warning: " << w << "\n";
  for (const std::string& p : result.problems) log << p << "\n";
  for (const std::string& w : result.warnings) log << w << "\n";
  WriteText(staging.folder() / "log.txt", log.str());
  if (notes_out) notes_out->insert(notes_out->end(), notes.begin(), notes.end());
  RunTiming timing;
  timing.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  timing.threads = std::max(1, threads);
  staging.Commit(&timing);
}

void ExecuteExternalRun(const RunSpec& run, const fs::path& sequence, const fs::path& runs_root,
                        bool replace_existing, std::vector<std::string>* notes_out, int threads,
                        bool /*alone_in_process: nothing is mapped here*/) {
  const auto start = std::chrono::steady_clock::now();
  auto reader = OpenRunSequence(run, sequence);
  const SequenceInfo& info = reader->info();

  RunStaging staging(runs_root, run, replace_existing);
  YAML::Node resolved = run.Resolved();
  resolved["dataset"]["sequence_folder"] = sequence.string();
  WriteText(staging.folder() / "config.resolved.yaml", YAML::Dump(resolved) + "\n");

  MapFiles files;
  files.map = run.ExternalMap();
  files.trajectory = run.ExternalTrajectory();
  files.time_offset_s = run.method.external.time_offset_s;
  files.options.label_field = run.method.external.label_field;
  files.options.class_map = run.method.external.class_map;
  files.options.ignore_unmapped_ids = run.method.external.ignore_unmapped_ids;
  files.options.max_median_distance_m = run.method.external.max_median_distance_m;
  const FileScoring scored = ScoreMapFiles(files, sequence, info, ScoringOf(run));

  WriteMetricsJson(staging.folder() / "metrics.json", scored.report);
  WriteCloudPly(staging.folder() / "map.ply", scored.cloud);
  if (!scored.trajectory.estimate.empty()) {
    WriteTumTrajectory(staging.folder() / "trajectory.tum", scored.trajectory.estimate, true);
  }
  std::vector<std::string> notes = RunNotes(run, info);
  if (const std::string skipped = RequestedGroups(run, {"runtime", "memory"}); !skipped.empty()) {
    notes.push_back("method " + run.method.name + " is external (its files are scored, nothing "
                    "is mapped here); not measured: " + skipped);
  }
  const InputReport& input = *scored.report.input;
  std::ostringstream log;
  log << "sequence " << sequence.string() << "\nmap " << input.map_file << " (" << input.map_format
      << ", " << input.num_file_elements << " " << input.map_kind << " elements, "
      << input.num_elements << " scored)\n";
  if (!input.trajectory_file.empty()) {
    log << "trajectory " << input.trajectory_file << " (" << input.num_trajectory_poses << " poses)\n";
  }
  for (const std::string& n : notes) log << "note: " << n << "\n";
  for (const std::string& w : input.warnings) log << "warning: " << w << "\n";
  WriteText(staging.folder() / "log.txt", log.str());
  if (notes_out) {
    notes_out->insert(notes_out->end(), notes.begin(), notes.end());
    for (const std::string& w : input.warnings) notes_out->push_back(run.method.name + ": " + w);
  }
  RunTiming timing;
  timing.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  timing.threads = std::max(1, threads);
  staging.Commit(&timing);
}

}  // namespace reefmap
