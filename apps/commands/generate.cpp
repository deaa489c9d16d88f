// reefmap generate <spec.yaml> --out <dir>: render a synthetic sequence from a scene spec.

#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "commands/commands.h"
#include "reefmap/core/status.h"
#include "reefmap/datasets/io/output_path.h"
#include "reefmap/experiments/command_line_config.h"
#include "reefmap/experiments/interrupt.h"
#include "reefmap/experiments/limits.h"
#include "reefmap/experiments/generate/generate_sequence.h"

namespace reefmap::cli {
namespace {

struct GenerateArgs {
  std::string spec;
  std::string out;
  std::optional<std::uint64_t> seed;
  bool overwrite = false;
  bool quiet = false;
  std::vector<std::string> sets;
  std::vector<std::string> limits;
};

int RunGenerate(const GenerateArgs& a) {
  SetLimitsFromCommandLine(a.limits);
  InstallInterruptHandlers();
  ProtectInputPath(a.spec);
  const GeneratorSpec spec = LoadGeneratorSpec(a.spec, ReadSpecOverrides(a.sets), a.seed);
  GenerateOptions options;
  options.overwrite = a.overwrite;
  options.show_progress = !a.quiet;
  const GenerateSummary s = GenerateSequence(spec, a.out, options);
  std::printf("sequence     %s\n", s.folder.string().c_str());
  std::printf("scene        %s, seed %llu: %zu triangles, %zu seen (%.1f m² of surface within "
              "the depth range)\n",
              s.scene.c_str(), static_cast<unsigned long long>(spec.seed), s.triangles,
              s.observed_triangles, s.visible_area_m2);
  std::printf("frames       %zu at %dx%d: %.2f ms per frame (render %.2f ms), %.2f s in total\n",
              s.frames, spec.camera.width, spec.camera.height, s.ms_per_frame,
              s.render_ms_per_frame, s.total_s);
  if (s.depth_pixels_clipped > 0) {
    std::printf("warning      %zu depth pixels beyond %.2f m written as missing (depth_scale %.0f)\n",
                s.depth_pixels_clipped, 65535.0 / spec.depth_scale, spec.depth_scale);
  }
  return kExitOk;
}

}  // namespace

void RegisterGenerateCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<GenerateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "generate", "Render a synthetic RGB-D sequence (with ground truth) from a scene spec");
  cmd->add_option("spec", args->spec, "Scene spec YAML (e.g. experiments/configs/scenes/room_small.yaml)")
      ->required();
  cmd->add_option("--out", args->out, "Output sequence folder")->required();
  cmd->add_option("--seed", args->seed, "Seed overriding the spec's seed");
  cmd->add_flag("--overwrite", args->overwrite,
                "Replace an existing output folder (only one reefmap wrote; never an input, the "
                "current or home folder)");
  AddLimitOption(cmd, &args->limits);
  cmd->add_option("--set", args->sets, "Override a spec field: dotted.key=value (repeatable)");
  cmd->add_flag("--quiet", args->quiet, "No progress bar");
  cmd->callback([args, exit_code] { *exit_code = RunGenerate(*args); });
}

}  // namespace reefmap::cli
