// reefmap: the command-line front end. Each verb lives in apps/commands/<verb>.cpp.

#include <iostream>
#include <new>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "commands/commands.h"
#include "reefmap/core/status.h"
#include "reefmap/experiments/build_info.h"
#include "reefmap/experiments/interrupt.h"
#include "reefmap/experiments/limits.h"

namespace reefmap::cli {

void AddLimitOption(CLI::App* cmd, std::vector<std::string>* settings) {
  std::string names;
  for (const LimitName& l : LimitNames()) names += (names.empty() ? "" : ", ") + std::string(l.name);
  cmd->add_option("--limit", *settings,
                  "Raise (or lower) a resource limit, name=value, repeatable (" + names + ")");
}

}  // namespace reefmap::cli

int main(int argc, char** argv) {
  CLI::App app{"reefmap: GPU-free dense semantic mapping research framework"};
  app.require_subcommand(1);
  app.set_version_flag("--version", reefmap::BuildIdentity());

  int exit_code = reefmap::cli::kExitOk;
  reefmap::cli::RegisterInfoCommand(app, &exit_code);
  reefmap::cli::RegisterMapCommand(app, &exit_code);
  reefmap::cli::RegisterRunCommand(app, &exit_code);
  reefmap::cli::RegisterEvaluateCommand(app, &exit_code);
  reefmap::cli::RegisterTableCommand(app, &exit_code);
  reefmap::cli::RegisterGenerateCommand(app, &exit_code);
  reefmap::cli::RegisterPreviewCommand(app, &exit_code);
  reefmap::cli::RegisterFigureCommand(app, &exit_code);
  reefmap::cli::RegisterSimulateCommand(app, &exit_code);

  try {
    app.parse(argc, argv);
  } catch (const reefmap::InterruptedError& e) {
    std::cerr << "stopped: " << e.what()
              << "; nothing half-written is left (complete results are kept)\n";
    return reefmap::cli::kExitInterrupted;
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : reefmap::cli::kExitUsage;
  } catch (const reefmap::InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return reefmap::cli::kExitInputError;
  } catch (const std::bad_alloc&) {
    std::cerr << "error: out of memory (coarsen the map, shorten the sequence, or give reefmap "
                 "more memory)\n";
    return reefmap::cli::kExitInputError;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return reefmap::cli::kExitInputError;
  }
  return exit_code;
}
