// reefmap preview <sequence> --frame N --out file.png: a contact sheet of one frame.

#include <cstdio>
#include <memory>
#include <string>

#include "commands/commands.h"
#include "reefmap/core/status.h"
#include "reefmap/datasets/io/image_io.h"
#include "reefmap/datasets/sequence_reader.h"
#include "reefmap/experiments/generate/contact_sheet.h"

namespace reefmap::cli {
namespace {

struct PreviewArgs {
  std::string folder;
  std::size_t frame = 0;
  std::string out;
  std::string format = "auto";
  ContactSheetOptions sheet;
};

int RunPreview(const PreviewArgs& a) {
  SequenceReadOptions read_options;
  read_options.format = ParseSequenceFormat(a.format);
  std::unique_ptr<SequenceReader> reader = OpenSequence(a.folder, read_options);
  const SequenceInfo& info = reader->info();
  if (a.frame >= info.num_frames) {
    throw InputError("--frame " + std::to_string(a.frame) + " is out of range: " + a.folder +
                     " has " + std::to_string(info.num_frames) + " frames");
  }
  for (;;) {
    ReadResult r = reader->Next();
    if (r.kind == ReadResult::Kind::kEnd) break;
    if (r.index != a.frame) continue;
    if (r.kind == ReadResult::Kind::kBadFrame) throw InputError(r.reason);
    WriteRgbPng(a.out, MakeContactSheet(r.frame, info.classes, a.sheet));
    std::printf("wrote %s (frame %zu of %s)\n", a.out.c_str(), a.frame, a.folder.c_str());
    return kExitOk;
  }
  throw InputError(a.folder + ": frame " + std::to_string(a.frame) + " was not produced by the reader");
}

}  // namespace

void RegisterPreviewCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<PreviewArgs>();
  CLI::App* cmd = app.add_subcommand(
      "preview", "Contact sheet of one frame: rgb | depth | labels | noisy labels");
  cmd->add_option("folder", args->folder, "Sequence folder (reefmap, TUM RGB-D or ICL-NUIM)")
      ->required();
  cmd->add_option("--frame", args->frame, "Frame index (0-based)")->capture_default_str();
  cmd->add_option("--out", args->out, "Output PNG")->required();
  cmd->add_option("--format", args->format, "Folder layout")
      ->check(CLI::IsMember({"auto", "reefmap", "tum", "icl"}))
      ->capture_default_str();
  cmd->add_option("--min-depth", args->sheet.min_depth_m, "Depth of the first colour, m (0 with "
                  "--max-depth 0: the frame's range)");
  cmd->add_option("--max-depth", args->sheet.max_depth_m, "Depth of the last colour, m");
  cmd->callback([args, exit_code] { *exit_code = RunPreview(*args); });
}

}  // namespace reefmap::cli
