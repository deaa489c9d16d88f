#pragma once
// Every CLI verb registers itself here, explicitly, from main.cpp (no static registration).

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "reefmap/core/enum_names.h"

namespace reefmap::cli {

// Exit codes shared by every verb.
inline constexpr int kExitOk = 0;
inline constexpr int kExitInputError = 1;  // bad file, bad config, bad frame
inline constexpr int kExitUsage = 2;       // bad command line (CLI11 reports it)
inline constexpr int kExitInterrupted = 130;  // Ctrl-C / SIGTERM: stopped after cleaning up

// The repeatable `--limit name=value` option of every verb that can run long (limits.h); the
// verb calls SetLimitsFromCommandLine(*settings) before it starts.
void AddLimitOption(CLI::App* cmd, std::vector<std::string>* settings);

// The choices of an option that names an enum value (CLI::IsMember(EnumChoices<E>())): every
// name of E's table (enum_names.h), so the list cannot drift from what ParseEnum accepts.
template <typename E>
std::vector<std::string> EnumChoices() {
  std::vector<std::string> names;
  for (const EnumNameEntry<E>& entry : EnumNames<E>::kTable) names.push_back(entry.name);
  return names;
}

// Each Register* adds one subcommand; its callback stores the verb's exit code in *exit_code.
void RegisterInfoCommand(CLI::App& app, int* exit_code);
void RegisterMapCommand(CLI::App& app, int* exit_code);
void RegisterRunCommand(CLI::App& app, int* exit_code);
void RegisterEvaluateCommand(CLI::App& app, int* exit_code);
void RegisterTableCommand(CLI::App& app, int* exit_code);
void RegisterGenerateCommand(CLI::App& app, int* exit_code);
void RegisterPreviewCommand(CLI::App& app, int* exit_code);
void RegisterFigureCommand(CLI::App& app, int* exit_code);
void RegisterSimulateCommand(CLI::App& app, int* exit_code);

}  // namespace reefmap::cli
