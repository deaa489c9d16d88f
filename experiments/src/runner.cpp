#include "reefmap/experiments/runner.h"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <chrono>
#include <fstream>
#include <map>
#include <mutex>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include "reefmap/core/parallelism.h"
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
#include "reefmap/experiments/generate/generate_sequence.h"
#include "reefmap/experiments/generate/generator_spec.h"
#include "reefmap/experiments/generate/observed_surface.h"
#include "reefmap/experiments/interrupt.h"
#include "reefmap/experiments/preflight.h"
#include "reefmap/datasets/io/output_path.h"
#include "reefmap/experiments/map_outputs.h"
#include "reefmap/experiments/map_sequence.h"
#include "reefmap/experiments/mapper_registry.h"
#include "reefmap/experiments/map_input.h"
#include "reefmap/experiments/progress.h"
#include "reefmap/experiments/score_map.h"
#include "reefmap/experiments/segmentation_source.h"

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

// The lock of one cache entry (<entry>.lock beside it), held while it is rendered.
class CacheEntryLock {
 public:
  CacheEntryLock(const fs::path& entry, bool show_progress) {
    std::error_code ec;
    fs::create_directories(entry.parent_path(), ec);
    const fs::path file = entry.parent_path() / (entry.filename().string() + ".lock");
    std::optional<FileLock> lock = FileLock::TryAcquire(file);
    if (!lock) {
      if (show_progress) {
        std::fprintf(stderr, "waiting for another process that renders %s\n", entry.filename().c_str());
      }
      lock = FileLock::Acquire(file);
    }
    lock_ = std::move(lock);
  }

 private:
  std::optional<FileLock> lock_;
};

// Sets the process-wide limits for the lifetime of the object, then restores the previous ones.
class ScopedResourceLimits {
 public:
  explicit ScopedResourceLimits(const ResourceLimits& limits) : previous_(CurrentResourceLimits()) {
    SetResourceLimits(limits);
  }
  ~ScopedResourceLimits() { SetResourceLimits(previous_); }

 private:
  ResourceLimits previous_;
};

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

}  // namespace

fs::path PrepareDataset(const DatasetSpec& dataset, std::uint64_t seed, const fs::path& runs_root,
                        bool show_progress, bool* generated) {
  if (generated != nullptr) *generated = false;
  if (!dataset.sequence.empty()) return dataset.sequence;
  const GeneratorSpec spec = LoadGeneratorSpec(dataset.generate, dataset.overrides, seed);
  // The layout version keys the cache too: folders of an older layout are generated anew.
  YAML::Node key;
  key["spec"] = YAML::Clone(spec.resolved);
  key["layout"] = kGeneratedSequenceLayout;
  const fs::path folder = runs_root / ".cache" /
                          (dataset.name + "-seed" + std::to_string(seed) + "-" + StableHash(key));
  if (fs::exists(folder / "sequence.yaml")) return folder;  // committed folders are complete
  // One process renders a cache entry; another one waits for it and then reuses it.
  const CacheEntryLock lock(folder, show_progress);
  if (fs::exists(folder / "sequence.yaml")) return folder;
  GenerateOptions options;
  options.overwrite = true;
  options.show_progress = show_progress;
  GenerateSequence(spec, folder, options);
  if (generated != nullptr) *generated = true;
  return folder;
}

namespace {

// The sequence of a run, read as its dataset says.
std::unique_ptr<SequenceReader> OpenRunSequence(const RunSpec& run, const fs::path& sequence) {
  return OpenSequence(sequence, DatasetReadOptions(run.dataset));
}

}  // namespace

void ExecuteRun(const RunSpec& run, const fs::path& sequence, const fs::path& runs_root,
                bool replace_existing, std::vector<std::string>* notes_out, int threads) {
  const auto start = std::chrono::steady_clock::now();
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
    report.runtime = SummariseRuntime(timings, created.mapper->Stats(), ReadPeakRssBytes());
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
  const std::vector<std::string> notes = RunNotes(run, info);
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

SweepPlan PlanSweep(const ExperimentConfig& config, const RunnerOptions& options) {
  SweepPlan plan;
  const std::vector<RunSpec> all = config.Runs();
  const std::vector<RunSpec> runs = SelectShard(all, options.shard);
  plan.matrix_runs = all.size();
  plan.shard_runs = runs.size();

  // Earlier timings below runs/<experiment>/<dataset>/<method>/<seed>/, by folder.
  struct Mean {
    double sum = 0.0;
    std::size_t n = 0;
    void Add(double v) { sum += v, ++n; }
  };
  std::map<std::string, double> by_folder;
  std::map<std::pair<std::string, std::string>, Mean> by_dataset_method;
  std::map<std::string, Mean> by_method;
  const fs::path root = options.runs_root / config.experiment;
  for (const fs::path& folder : FindCompleteRuns(root)) {
    RunTiming t;
    if (!ReadRunTiming(folder, &t)) continue;
    const fs::path rel = fs::relative(folder, root);
    std::vector<std::string> parts;
    for (const fs::path& p : rel) parts.push_back(p.string());
    if (parts.size() != 3) continue;  // not <dataset>/<method>/<seed>
    const double cpu_s = t.wall_s * t.threads;
    ++plan.earlier_timings;
    by_folder[rel.generic_string()] = cpu_s;
    by_dataset_method[{parts[0], parts[1]}].Add(cpu_s);
    by_method[parts[1]].Add(cpu_s);
  }

  for (const RunSpec& run : runs) {
    if (InspectRun(options.runs_root, run) == RunState::kComplete) {
      ++plan.complete;
      continue;
    }
    ++plan.to_run;
    const std::string dataset = run.dataset.name, method = run.method.name;
    double estimate = -1.0;
    if (const auto it = by_folder.find(dataset + "/" + method + "/" + std::to_string(run.seed));
        it != by_folder.end()) {
      estimate = it->second;
    } else if (const auto dm = by_dataset_method.find({dataset, method});
               dm != by_dataset_method.end()) {
      estimate = dm->second.sum / dm->second.n;
    } else if (const auto m = by_method.find(method); m != by_method.end()) {
      estimate = m->second.sum / m->second.n;
    }
    if (estimate >= 0.0) {
      ++plan.timed;
      plan.estimated_cpu_s += estimate;
    }
  }
  return plan;
}

namespace {

std::string Duration(double seconds) {
  char buffer[64];
  if (seconds < 120.0) {
    std::snprintf(buffer, sizeof(buffer), "%.0f s", seconds);
  } else if (seconds < 7200.0) {
    std::snprintf(buffer, sizeof(buffer), "%.1f min", seconds / 60.0);
  } else {
    std::snprintf(buffer, sizeof(buffer), "%.1f h", seconds / 3600.0);
  }
  return buffer;
}

}  // namespace

std::string DescribeSweepPlan(const std::string& experiment, const Shard& shard,
                              const SweepPlan& plan) {
  std::ostringstream out;
  out << experiment << ": " << plan.matrix_runs << " runs";
  if (shard.count > 1) {
    char share[32];
    std::snprintf(share, sizeof(share), "%.1f", plan.matrix_runs == 0 ? 0.0
                  : 100.0 * static_cast<double>(plan.shard_runs) / plan.matrix_runs);
    out << "; shard " << shard.index << "/" << shard.count << ": " << plan.shard_runs
        << " runs (" << share << " %)";
  }
  out << ", " << plan.complete << " complete, " << plan.to_run << " to run";
  if (plan.to_run == 0) return out.str();
  if (plan.timed == 0) {
    out << "; no earlier timings to estimate the CPU time from";
    return out.str();
  }
  out << "; estimated CPU time " << Duration(plan.estimated_cpu_s);
  if (plan.timed < plan.to_run) {
    out << " for " << plan.timed << " of them (" << plan.to_run - plan.timed
        << " without an earlier timing)";
  }
  out << ", from " << plan.earlier_timings << " earlier runs' timings";
  return out.str();
}

void ExecuteExternalRun(const RunSpec& run, const fs::path& sequence, const fs::path& runs_root,
                        bool replace_existing, std::vector<std::string>* notes_out, int threads) {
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

void PrepareExternalInputs(std::vector<RunSpec>* runs) {
  std::map<std::string, std::vector<std::string>> missing;  // file → the runs that need it
  for (RunSpec& run : *runs) {
    if (!run.method.external.enabled()) continue;
    std::vector<fs::path> files = {run.ExternalMap()};
    if (!run.method.external.trajectory.empty()) files.push_back(run.ExternalTrajectory());
    if (!run.method.external.class_map.empty()) files.push_back(run.method.external.class_map);
    std::string fingerprint;
    for (const fs::path& f : files) {
      if (!fs::is_regular_file(f)) {
        missing[f.string()].push_back(run.RelativeFolder().generic_string());
        continue;
      }
      std::ifstream in(f, std::ios::binary);
      YAML::Node content;
      content = std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      fingerprint += StableHash(content);
    }
    run.method.external.inputs_hash = fingerprint;
  }
  if (missing.empty()) return;
  std::string text = std::to_string(missing.size()) + " file(s) of external methods not found:";
  for (const auto& [file, ids] : missing) {
    text += "\n  " + file + " (run" + (ids.size() > 1 ? "s " : " ");
    for (std::size_t i = 0; i < ids.size(); ++i) text += (i ? ", " : "") + ids[i];
    text += ")";
  }
  throw InputError(text);
}

RunnerSummary RunExperiment(const ExperimentConfig& config, const RunnerOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  RunnerSummary summary;
  const ScopedResourceLimits limits(config.limits);
  // Every dataset's spec and overrides, every method's options and every map's memory are
  // checked before anything runs, naming the config's lines.
  PreflightExperiment(config);
  PrepareRunsFolder(options.runs_root);
  summary.stale_removed = RemoveStaleStagingFolders(options.runs_root, true);
  std::vector<RunSpec> runs = SelectShard(config.Runs(), options.shard);
  summary.total = runs.size();
  PrepareExternalInputs(&runs);

  // Decide everything before running anything: a stale run folder is an error up front.
  std::vector<const RunSpec*> pending;
  for (const RunSpec& run : runs) {
    std::string on_disk;
    switch (InspectRun(options.runs_root, run, &on_disk)) {
      case RunState::kComplete:
        ++summary.skipped;
        break;
      case RunState::kDifferentConfig:
        if (!options.replace_changed) {
          throw InputError((options.runs_root / run.RelativeFolder()).string() +
                           ": holds a complete run of a different config (hash " + on_disk +
                           ", this config " + run.Hash() +
                           "); use --replace-changed to re-run it, or another runs folder");
        }
        pending.push_back(&run);
        break;
      case RunState::kMissing:
        pending.push_back(&run);
        break;
    }
  }

  // Datasets first, serially and once each.
  std::map<std::string, fs::path> sequences;
  for (const RunSpec* run : pending) {
    const std::string key = run->dataset.name + "#" + std::to_string(run->seed);
    if (sequences.count(key) == 0) {
      if (InterruptRequested()) {
        summary.interrupted = true;
        return summary;
      }
      bool generated = false;
      try {
        sequences[key] = PrepareDataset(run->dataset, run->seed, options.runs_root,
                                        options.show_progress, &generated);
      } catch (const InterruptedError&) {
        summary.interrupted = true;
        summary.interrupted_work.push_back("dataset " + run->dataset.name + " (seed " +
                                           std::to_string(run->seed) + ")");
        return summary;
      }
      ++(generated ? summary.datasets_generated : summary.datasets_reused);
    }
  }
  {
    std::vector<RunSpec> pending_runs;
    for (const RunSpec* run : pending) pending_runs.push_back(*run);
    PreflightMappers(config, pending_runs, sequences);
  }

  ProgressBar progress(config.experiment, pending.size(), options.show_progress);
  std::atomic<std::size_t> next{0};
  std::mutex mutex;
  std::vector<const RunSpec*> deferred;  // locked by another process when their turn came
  const int jobs = std::max(1, std::min<int>(options.jobs, static_cast<int>(pending.size())));
  // Runs `run` under its lock: a run another process completed meanwhile is not redone.
  auto execute_locked = [&](const RunSpec& run) {
    std::string on_disk;
    const RunState state = InspectRun(options.runs_root, run, &on_disk);
    if (state == RunState::kComplete || (state == RunState::kDifferentConfig && !options.replace_changed)) {
      std::lock_guard<std::mutex> lock(mutex);
      if (state == RunState::kComplete) {
        ++summary.done_elsewhere;
      } else {
        summary.failures.push_back(run.RelativeFolder().string() +
                                   ": another process wrote a run of a different config (hash " +
                                   on_disk + ") while this one waited");
      }
      return;
    }
    std::vector<std::string> notes;
    const auto execute = run.method.external.enabled() ? ExecuteExternalRun : ExecuteRun;
    execute(run, sequences.at(run.dataset.name + "#" + std::to_string(run.seed)),
            options.runs_root, options.replace_changed, &notes, ThreadsPerJob(jobs));
    std::lock_guard<std::mutex> lock(mutex);
    ++summary.completed;
    for (const std::string& n : notes) summary.notes.insert("dataset " + run.dataset.name + ": " + n);
  };
  auto attempt = [&](const RunSpec& run, bool wait) {
    try {
      std::optional<FileLock> lock = TryLockRun(options.runs_root, run);
      if (!lock && !wait) {
        std::lock_guard<std::mutex> guard(mutex);
        deferred.push_back(&run);
        return false;
      }
      if (!lock) lock = LockRun(options.runs_root, run);
      execute_locked(run);
    } catch (const InterruptedError&) {
      std::lock_guard<std::mutex> guard(mutex);
      summary.interrupted = true;
      summary.interrupted_work.push_back("run " + run.RelativeFolder().generic_string());
    } catch (const std::bad_alloc&) {
      std::lock_guard<std::mutex> guard(mutex);
      summary.failures.push_back(run.RelativeFolder().string() +
                                 ": out of memory (the run's map or its evaluation did not fit)");
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> guard(mutex);
      summary.failures.push_back(run.RelativeFolder().string() + ": " + e.what());
    }
    return true;
  };
  auto worker = [&] {
    // Each concurrent run gets its share of the cores; a parallel loop never waits for a helper
    // that another process holds (core/parallelism.h).
    ConfigureParallelismForThisThread(ThreadsPerJob(jobs));
    for (std::size_t i = next++; i < pending.size(); i = next++) {
      if (InterruptRequested()) break;
      if (attempt(*pending[i], false)) progress.Advance();
    }
    // Then the runs other processes were computing: wait for each, and redo it only when that
    // process died before completing it.
    for (;;) {
      const RunSpec* run = nullptr;
      {
        std::lock_guard<std::mutex> guard(mutex);
        if (deferred.empty() || InterruptRequested()) break;
        run = deferred.back();
        deferred.pop_back();
      }
      attempt(*run, true);
      progress.Advance();
    }
  };
  std::vector<std::thread> threads;
  for (int j = 1; j < jobs; ++j) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  if (InterruptRequested()) summary.interrupted = true;
  summary.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

std::set<std::string> RunIds(const ExperimentConfig& config) {
  std::set<std::string> ids;
  for (const RunSpec& run : config.Runs()) ids.insert(run.RelativeFolder().generic_string());
  return ids;
}

ResultsTable CollectResultsTable(const std::vector<fs::path>& run_folders, const TableSpec& spec,
                                 const std::set<std::string>* only_runs) {
  const bool per_dataset = spec.rows != "method";
  std::map<std::pair<std::string, std::string>, RunGroup> groups;  // rows: dataset/method
  std::map<std::string, std::vector<DatasetSeedRun>> method_runs;  // rows: method
  std::set<std::string> seen;
  for (const fs::path& root : run_folders) {
    if (!fs::is_directory(root)) throw InputError(root.string() + ": runs folder not found");
    for (const fs::path& folder : FindCompleteRuns(root)) {
      YAML::Node config = LoadRunConfig(folder);
      const std::string dataset = config["dataset"]["name"].as<std::string>("?");
      const std::string method = config["method"]["name"].as<std::string>("?");
      const std::string id = config["experiment"].as<std::string>("?") + "/" + dataset + "/" +
                             method + "/" + config["seed"].as<std::string>("?");
      if (only_runs && only_runs->count(id) == 0) continue;  // not in the config's matrix
      if (!seen.insert(id).second) continue;  // the same run merged from two shard copies
      std::ifstream in(folder / "metrics.json");
      const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      auto metrics = FlattenMetricsJson(text, (folder / "metrics.json").string());
      if (per_dataset) {
        RunGroup& g = groups[{dataset, method}];
        g.keys = {dataset, method};
        g.seeds.push_back(std::move(metrics));
      } else {
        // Datasets of different experiments are different datasets of the average.
        method_runs[method].push_back({config["experiment"].as<std::string>("?") + "/" + dataset,
                                       config["seed"].as<std::string>("?"), std::move(metrics)});
      }
    }
  }
  const std::vector<MetricColumnSpec> columns = spec.columns.empty() ? DefaultTableColumns() : spec.columns;
  std::vector<RunGroup> list;
  if (per_dataset) {
    for (auto& [key, g] : groups) list.push_back(std::move(g));
    ResultsTable table = BuildResultsTable({"dataset", "method"}, columns, list);
    table.group_key_count = 1;  // bold: the best method per dataset
    return table;
  }
  // A method row of a config's table averages over its whole matrix: every run must be there.
  if (only_runs) {
    std::size_t missing = 0;
    std::string first_missing;
    for (const std::string& id : *only_runs) {
      if (seen.count(id) == 0 && missing++ == 0) first_missing = id;
    }
    if (missing > 0) {
      throw IncompleteTableError("table rows: method averages over every run of the config, and " +
                       std::to_string(missing) + " of " + std::to_string(only_runs->size()) +
                       " are not here (e.g. " + first_missing + ")");
    }
  }
  // Method rows compare like with like only when every method covers the same datasets.
  std::set<std::string> first_datasets;
  for (const auto& [method, runs] : method_runs) {
    std::set<std::string> datasets;
    for (const DatasetSeedRun& run : runs) datasets.insert(run.dataset);
    if (list.empty()) first_datasets = datasets;
    if (datasets != first_datasets) {
      std::string only_one;  // a dataset one of the two methods lacks
      for (const std::string& d : datasets) {
        if (first_datasets.count(d) == 0) only_one = d + " (only " + method + ")";
      }
      for (const std::string& d : first_datasets) {
        if (datasets.count(d) == 0) only_one = d + " (only " + method_runs.begin()->first + ")";
      }
      throw InputError("table rows: method: methods " + method_runs.begin()->first + " and " +
                       method + " ran on different datasets, e.g. " + only_one +
                       "; use rows: dataset/method");
    }
    list.push_back(AverageSeedsOverDatasets(method, runs));
  }
  return BuildResultsTable({"method"}, columns, list);
}

}  // namespace reefmap
