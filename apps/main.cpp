// reefmap: the command-line front end. Each verb lives in apps/commands/<verb>.cpp.

#include <iostream>

#include <CLI/CLI.hpp>

#include "commands/commands.h"
#include "reefmap/core/status.h"
#include "reefmap/core/version.h"

int main(int argc, char** argv) {
  CLI::App app{"reefmap: GPU-free dense semantic mapping research framework"};
  app.require_subcommand(1);
  app.set_version_flag("--version", reefmap::kReefmapVersion);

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
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : reefmap::cli::kExitUsage;
  } catch (const reefmap::InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return reefmap::cli::kExitInputError;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return reefmap::cli::kExitInputError;
  }
  return exit_code;
}
