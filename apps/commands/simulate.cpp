// reefmap simulate <mission.yaml> --out <dir>: a closed-loop navigation mission (thesis ch. 2–3)
// on a rendered scene; trajectories, metrics and figures, optionally a recorded RGB-D sequence.

#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "commands/commands.h"
#include "reefmap/datasets/io/output_path.h"
#include "reefmap/experiments/interrupt.h"
#include "reefmap/experiments/limits.h"
#include "reefmap/experiments/simulate/simulate.h"

namespace reefmap::cli {
namespace {

struct SimulateArgs {
  std::string mission;
  std::string out;
  std::optional<std::uint64_t> seed;
  bool overwrite = false;
  bool no_sequence = false;
  bool quiet = false;
  std::vector<std::string> limits;
};

int RunSimulate(const SimulateArgs& a) {
  SetLimitsFromCommandLine(a.limits);
  InstallInterruptHandlers();
  ProtectInputPath(a.mission);
  const MissionConfig config = LoadMissionConfig(a.mission, a.seed);
  SimulateOptions options;
  options.overwrite = a.overwrite;
  options.render_sequence = !a.no_sequence;
  options.show_progress = !a.quiet;
  const SimulateSummary s = RunSimulation(config, a.out, options);
  std::printf("mission      %s (%s, scene %s, seed %llu)\n", config.name.c_str(),
              EnumName(config.kind), config.scene_name.c_str(),
              static_cast<unsigned long long>(config.seed));
  std::printf("simulated    %.1f s in %zu control steps\n", s.simulated_s, s.steps);
  std::printf("wall time    %.2f s closed loop (%.2f ms rendering per step), %.2f s scene build\n",
              s.mission_wall_s, s.render_ms_per_step, s.scene_build_s);
  for (const auto& [name, value] : s.metrics) std::printf("  %-28s %.4g\n", name.c_str(), value);
  if (s.sequence_frames > 0) {
    std::printf("sequence     %zu frames in %.2f s -> %s/sequence\n", s.sequence_frames,
                s.sequence_wall_s, s.folder.string().c_str());
  }
  std::printf("output       %s\n", s.folder.string().c_str());
  return kExitOk;
}

}  // namespace

void RegisterSimulateCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "simulate", "Run a closed-loop navigation mission (diver or terrain following) on a rendered scene");
  cmd->add_option("mission", args->mission,
                  "Mission YAML (e.g. experiments/configs/missions/diver_coral_reef.yaml)")
      ->required();
  cmd->add_option("--out", args->out, "Output folder")->required();
  cmd->add_option("--seed", args->seed, "Seed overriding the mission's seed");
  cmd->add_flag("--overwrite", args->overwrite,
                "Replace an existing output folder (only one reefmap wrote; never an input, the "
                "current or home folder)");
  AddLimitOption(cmd, &args->limits);
  cmd->add_flag("--no-sequence", args->no_sequence, "Skip rendering the recorded sequence");
  cmd->add_flag("--quiet", args->quiet, "No progress bar");
  cmd->callback([args, exit_code] { *exit_code = RunSimulate(*args); });
}

}  // namespace reefmap::cli
