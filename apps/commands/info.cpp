#include "commands/commands.h"

namespace reefmap::cli {
void RegisterInfoCommand(CLI::App& app, int* exit_code) {
  app.add_subcommand("info", "Summarise a sequence folder (work in progress)")
      ->callback([exit_code] { *exit_code = kExitInputError; });
}
}  // namespace reefmap::cli
