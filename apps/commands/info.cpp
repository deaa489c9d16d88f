// reefmap info <folder>: what a sequence holds, read through the same reader the mappers use.

#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "commands/commands.h"
#include "reefmap/datasets/sequence_reader.h"
#include "reefmap/datasets/sequence_summary.h"

namespace reefmap::cli {
namespace {

struct InfoArgs {
  std::string folder;
  std::string format = "auto";
  std::string pose_source = "groundtruth";
  std::string camera;
  double max_dt_s = 0.02;
  std::size_t depth_stride = 1;
  bool allow_bad_frames = false;
};

void Print(const SequenceSummary& s) {
  const SequenceInfo& i = s.info;
  const PinholeCamera& c = i.camera;
  std::printf("sequence     %s\n", i.folder.string().c_str());
  std::printf("format       %s (%s)\n", EnumName(i.format), i.description.c_str());
  std::printf("frames       %zu associated (%zu good, %zu bad); unmatched rgb %zu, depth %zu\n",
              i.num_frames, s.good_frames, s.bad_frames.size(), i.unmatched_rgb,
              i.unmatched_depth);
  std::printf("camera       %dx%d  fx %.3f  fy %.3f  cx %.3f  cy %.3f\n", c.width, c.height, c.fx,
              c.fy, c.cx, c.cy);
  std::printf("depth scale  %.1f per metre\n", i.depth_scale);
  std::printf("duration     %.3f s (stamps %.6f .. %.6f)\n", s.duration_s, i.first_stamp,
              i.last_stamp);
  if (i.has_trajectory) {
    std::printf("trajectory   %.3f m, %.1f deg rotation, %zu frames with a pose\n",
                s.trajectory_length_m, s.trajectory_rotation_deg, s.frames_with_pose);
  } else {
    std::printf("trajectory   none\n");
  }
  const DepthStatistics& d = s.depth;
  std::printf("depth        %.1f %% valid; min %.3f  median %.3f  mean %.3f  max %.3f m\n",
              100.0 * d.valid_fraction(), d.min_m, d.median_m, d.mean_m, d.max_m);
  std::printf("labels       %s%s\n", i.has_labels ? "segmentation input" : "none",
              i.has_gt_labels ? " + ground truth" : "");
  if (!i.classes.empty()) {
    std::printf("classes      %zu\n", i.classes.size());
    for (std::size_t k = 0; k < i.classes.size(); ++k) {
      const ClassInfo& ci = i.classes[k];
      std::printf("  %5u  %-20s  rgb(%3u,%3u,%3u)", ci.id, ci.name.c_str(), ci.r, ci.g, ci.b);
      if (i.has_labels) std::printf("  %zu labelled pixels", s.label_pixels_per_class[k]);
      std::printf("\n");
    }
  }
  if (!i.scene_mesh.empty()) std::printf("scene mesh   %s\n", i.scene_mesh.string().c_str());
  for (const auto& [k, v] : i.provenance) std::printf("provenance   %s: %s\n", k.c_str(), v.c_str());
}

int RunInfo(const InfoArgs& a) {
  SequenceReadOptions options;
  ParseEnum(a.format, &options.format).ThrowIfError();
  ParseEnum(a.pose_source, &options.pose_source).ThrowIfError();
  options.camera_preset = a.camera;
  options.max_association_dt_s = a.max_dt_s;
  std::unique_ptr<SequenceReader> reader = OpenSequence(a.folder, options);
  SummaryOptions summary_options;
  summary_options.depth_stride_frames = a.depth_stride;
  const SequenceSummary summary = SummarizeSequence(*reader, summary_options);
  Print(summary);
  for (const std::string& reason : summary.bad_frames) std::cerr << "bad frame: " << reason << "\n";
  if (!summary.bad_frames.empty() && !a.allow_bad_frames) {
    std::cerr << "error: " << summary.bad_frames.size() << " bad frame(s) in " << a.folder
              << " (pass --allow-bad-frames to report them without failing)\n";
    return kExitInputError;
  }
  return kExitOk;
}

}  // namespace

void RegisterInfoCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<InfoArgs>();
  CLI::App* cmd = app.add_subcommand(
      "info", "Summarise a sequence: frames, camera, duration, classes, trajectory, depth");
  cmd->add_option("folder", args->folder, "Sequence folder (reefmap, TUM RGB-D or ICL-NUIM)")
      ->required();
  cmd->add_option("--format", args->format, "Folder layout")
      ->check(CLI::IsMember(EnumChoices<SequenceFormat>()))
      ->capture_default_str();
  cmd->add_option("--pose-source", args->pose_source, "Trajectory giving T_W_C")
      ->check(CLI::IsMember(EnumChoices<PoseSource>()))
      ->capture_default_str();
  cmd->add_option("--camera", args->camera,
                  "Camera preset name (third_party_configs/cameras) or file overriding the "
                  "format's default intrinsics");
  cmd->add_option("--max-dt", args->max_dt_s, "Largest stamp difference for association, s")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--depth-stride", args->depth_stride,
                  "Compute depth statistics on every N-th frame")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_flag("--allow-bad-frames", args->allow_bad_frames,
                "Exit 0 even when some frames cannot be read");
  cmd->callback([args, exit_code] { *exit_code = RunInfo(*args); });
}

}  // namespace reefmap::cli
