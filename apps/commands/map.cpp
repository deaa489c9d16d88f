// reefmap map <sequence> --method <mapper> --out <dir>: one mapper over one sequence.

#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands/commands.h"
#include "reefmap/core/parallelism.h"
#include "reefmap/datasets/io/output_path.h"
#include "reefmap/datasets/io/staged_folder.h"
#include "reefmap/datasets/sequence_reader.h"
#include "reefmap/eval/runtime/runtime_metrics.h"
#include "reefmap/experiments/command_line_config.h"
#include "reefmap/experiments/experiment_config.h"
#include "reefmap/experiments/interrupt.h"
#include "reefmap/experiments/limits.h"
#include "reefmap/experiments/map_outputs.h"
#include "reefmap/experiments/map_sequence.h"
#include "reefmap/experiments/mapper_registry.h"
#include "reefmap/experiments/preflight.h"
#include "reefmap/experiments/segmentation_source.h"

namespace reefmap::cli {
namespace {

struct MapArgs {
  std::string sequence;
  std::string method = "surfel";
  std::string config;
  std::string out;
  std::string format = "auto";
  std::string pose_source = "groundtruth";
  std::string camera;
  std::vector<std::string> set;
  std::size_t max_frames = 0;
  std::uint64_t seed = 1;
  int threads = 0;
  std::string colour_by = "rgb";
  bool per_class = false;
  bool overwrite = false;
  bool allow_bad_frames = false;
  bool quiet = false;
  std::vector<std::string> limits;
};

int RunMap(const MapArgs& a) {
  SetLimitsFromCommandLine(a.limits);
  InstallInterruptHandlers();
  ProtectInputPath(a.sequence);
  if (!a.config.empty()) ProtectInputPath(a.config);
  if (!a.camera.empty() && std::filesystem::exists(a.camera)) ProtectInputPath(a.camera);
  if (a.threads > 0) ConfigureParallelismForThisThread(a.threads);
  SequenceReadOptions read_options;
  ParseEnum(a.format, &read_options.format).ThrowIfError();
  ParseEnum(a.pose_source, &read_options.pose_source).ThrowIfError();
  read_options.camera_preset = a.camera;
  auto reader = OpenSequence(a.sequence, read_options);
  const SequenceInfo& info = reader->info();

  // A label-free recording is mapped geometry only: colourings and per-class clouds that need
  // classes are refused before anything is written.
  const std::string geometry_only = GeometryOnlyNote(info.classes);
  if (!geometry_only.empty() && (a.colour_by != "rgb" || a.per_class)) {
    throw InputError(a.sequence + ": " + (a.per_class ? "--per-class" : "--colour-by " + a.colour_by) +
                     " needs classes, but " + geometry_only);
  }

  const YAML::Node block = ReadMethodBlock(a.config, a.set);
  const OptionsSource source{std::filesystem::path(a.config.empty() ? std::string("--set") : a.config), ""};
  CreatedMapper created = CreateMapper(a.method, block["options"], block["semantics"], source,
                                       MapperContext{info.camera, info.classes, a.seed});
  YAML::Node resolved_segmentation;
  const SegmentationSourceOptions segmentation = ReadSegmentationSource(
      block["segmentation"], source, info.classes, &resolved_segmentation);
  MapOutputOptions output_options{ColourBy::kRgb, a.per_class, true, true};
  ParseEnum(a.colour_by, &output_options.colour_by).ThrowIfError();
  {
    // Absurd resolutions fail now, not after the machine's memory is gone.
    ObservedRegion region;
    region.camera = info.camera;
    region.frames = a.max_frames > 0 ? std::min(a.max_frames, info.num_frames) : info.num_frames;
    CheckMapMemory("--method " + a.method, a.method, created.resolved["options"], region, false);
  }

  StagedFolder out(a.out, a.overwrite);
  {
    YAML::Node resolved;
    resolved["sequence"] = std::filesystem::absolute(a.sequence).string();
    resolved["format"] = EnumName(info.format);
    resolved["pose_source"] = a.pose_source;
    resolved["method"] = a.method;
    resolved["seed"] = a.seed;
    resolved["max_frames"] = a.max_frames;
    resolved["options"] = created.resolved["options"];
    resolved["semantics"] = created.resolved["semantics"];
    resolved["segmentation"] = resolved_segmentation;
    const std::filesystem::path file = out.path() / "config.resolved.yaml";
    std::ofstream stream(file);
    stream << YAML::Dump(resolved) << "\n";
    stream.flush();
    if (!stream) throw InputError(file.string() + ": write failed");
  }
  MapSequenceOptions map_options;
  map_options.max_frames = a.max_frames;
  map_options.show_progress = !a.quiet;
  map_options.progress_label = a.method;
  map_options.prepare_frame = [&](Frame* f) { return ApplySegmentationSource(segmentation, f); };
  const MapSequenceResult result = MapSequence(*reader, *created.mapper, map_options);
  for (const std::string& p : result.problems) std::cerr << p << "\n";
  for (const std::string& w : result.warnings) std::cerr << w << "\n";
  CheckFramePolicy(result, a.allow_bad_frames).WithContext(a.sequence + ": ").ThrowIfError();

  std::vector<StageTimings> timings;
  for (const FrameRecord& f : result.frames) timings.push_back(f.timings);
  WriteTimingsCsv(out.path() / "timings.csv", timings);
  WriteMapOutputs(*created.mapper, info.classes, out.path(), output_options);
  {
    const std::filesystem::path file = out.path() / "log.txt";
    std::ofstream log(file);
    if (!geometry_only.empty()) log << "note: " << geometry_only << "\n";
    for (const std::string& p : result.problems) log << p << "\n";
    for (const std::string& w : result.warnings) log << w << "\n";
    log.flush();
    if (!log) throw InputError(file.string() + ": write failed");
  }
  out.Commit();

  const MapperStats stats = created.mapper->Stats();
  const RuntimeResult runtime = SummariseRuntime(timings, stats, ReadPeakRssBytes());
  std::printf("mapped     %zu frames with %s (%zu bad, %zu rejected; see log.txt)\n",
              result.frames.size(), a.method.c_str(), result.bad_frames, result.rejected_frames);
  std::printf("map        %s\n", stats.BriefReport().c_str());
  std::printf("per frame  median %.2f ms, p95 %.2f ms\n", runtime.frame_ms.median,
              runtime.frame_ms.p95);
  for (const StageRuntime& s : runtime.stages) {
    std::printf("  %-16s median %8.3f ms  p95 %8.3f ms\n", s.stage.c_str(), s.ms.median, s.ms.p95);
  }
  std::printf("written    %s\n", out.final_path().string().c_str());
  if (!geometry_only.empty()) std::fprintf(stderr, "note: %s\n", geometry_only.c_str());
  return kExitOk;
}

}  // namespace

void RegisterMapCommand(CLI::App& app, int* exit_code) {
  auto a = std::make_shared<MapArgs>();
  CLI::App* cmd = app.add_subcommand("map", "Run one mapper over one sequence and write the map");
  cmd->add_option("sequence", a->sequence, "Sequence folder (reefmap, TUM RGB-D or ICL-NUIM)")
      ->required();
  cmd->add_option("--method", a->method, "Mapper: " + [] {
        std::string names;
        for (const auto& n : MapperNames()) names += (names.empty() ? "" : ", ") + n;
        return names;
      }())
      ->capture_default_str();
  cmd->add_option("--config", a->config,
                  "YAML file with options:, semantics: and segmentation: blocks");
  cmd->add_option("--set", a->set, "Override, e.g. --set options.voxel_size_m=0.02");
  cmd->add_option("--out", a->out, "Output folder (written atomically)")->required();
  cmd->add_option("--format", a->format, "Folder layout")
      ->check(CLI::IsMember(EnumChoices<SequenceFormat>()))
      ->capture_default_str();
  cmd->add_option("--pose-source", a->pose_source, "Trajectory giving T_W_C")
      ->check(CLI::IsMember(EnumChoices<PoseSource>()))
      ->capture_default_str();
  cmd->add_option("--camera", a->camera, "Camera preset or file overriding the intrinsics");
  cmd->add_option("--max-frames", a->max_frames, "Stop after N frames (0 = all)")
      ->capture_default_str();
  cmd->add_option("--seed", a->seed, "Seed of the mapper's random choices")->capture_default_str();
  cmd->add_option("--threads", a->threads,
                  "Threads per parallel loop (0 = OMP_NUM_THREADS if set, else every core); "
                  "the map does not depend on it")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--colour-by", a->colour_by, "Colours in the exported map")
      ->check(CLI::IsMember(EnumChoices<ColourBy>()))
      ->capture_default_str();
  cmd->add_flag("--per-class", a->per_class, "Also write classes/<name>.ply per fused class");
  cmd->add_flag("--overwrite", a->overwrite,
                "Replace an existing output folder (only one reefmap wrote; never an input, the "
                "current or home folder)");
  cmd->add_flag("--allow-bad-frames", a->allow_bad_frames,
                "Map the readable frames when some cannot be read or are rejected (default: fail)");
  cmd->add_flag("--quiet", a->quiet, "No progress bar");
  AddLimitOption(cmd, &a->limits);
  cmd->callback([a, exit_code] { *exit_code = RunMap(*a); });
}

}  // namespace reefmap::cli
