// reefmap preview <sequence> --frame N --out file.png: a contact sheet of one frame, or with
// --panel one of the thesis' single-frame figures (superpixels, binary mask, segmented image).

#include <cstdio>
#include <memory>
#include <string>

#include "commands/commands.h"
#include "reefmap/core/status.h"
#include "reefmap/datasets/io/image_io.h"
#include "reefmap/datasets/io/output_path.h"
#include "reefmap/datasets/sequence_reader.h"
#include "reefmap/experiments/generate/contact_sheet.h"
#include "reefmap/experiments/generate/frame_figures.h"

namespace reefmap::cli {
namespace {

struct PreviewArgs {
  std::string folder;
  std::size_t frame = 0;
  std::string out;
  std::string format = "auto";
  bool overwrite = false;
  ContactSheetOptions sheet;
  std::string panel;                       // empty: the contact sheet
  std::string segmentation = "colour_threshold";
  std::string object_class, background_class;
  int grid_size_px = 0;                    // 0: the surfel mapper's default
  int scale = 1;
};

FramePanel PanelOf(const PreviewArgs& a) {
  FramePanel panel = FramePanel::kRgb;
  ParseEnum(a.panel, &panel).ThrowIfError();
  return panel;
}

// The panel's options from the command line; the segmentation block is read like a method's.
FramePanelOptions PanelOptions(const PreviewArgs& a, const ClassList& classes) {
  FramePanelOptions o;
  if (a.grid_size_px > 0) o.slic.grid_size_px = a.grid_size_px;
  o.scale = a.scale;
  o.mask_class = a.object_class;
  const FramePanel panel = PanelOf(a);
  if (panel == FramePanel::kMask && a.object_class.empty()) {
    throw InputError("--panel mask needs --class (the class drawn black)");
  }
  if (panel == FramePanel::kMask || panel == FramePanel::kSegmented) {
    YAML::Node block;
    block["source"] = a.segmentation;
    if (a.segmentation == "colour_threshold") {
      if (a.object_class.empty() || a.background_class.empty()) {
        throw InputError("--segmentation colour_threshold needs --class and --background-class");
      }
      block["object_class"] = a.object_class;
      block["background_class"] = a.background_class;
    }
    YAML::Node resolved;
    o.segmentation = ReadSegmentationSource(block, OptionsSource{a.folder, "--segmentation "},
                                            classes, &resolved);
  }
  return o;
}

int RunPreview(const PreviewArgs& a) {
  ProtectInputPath(a.folder);
  CheckOutputFile(a.out, a.overwrite);
  SequenceReadOptions read_options;
  ParseEnum(a.format, &read_options.format).ThrowIfError();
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
    if (a.panel.empty()) {
      WriteRgbPng(a.out, MakeContactSheet(r.frame, info.classes, a.sheet));
    } else {
      WriteRgbPng(a.out, MakeFramePanel(r.frame, info.camera, info.classes, PanelOf(a),
                                        PanelOptions(a, info.classes)));
    }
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
  cmd->add_flag("--overwrite", args->overwrite, "Replace an existing output file");
  cmd->add_option("--format", args->format, "Folder layout")
      ->check(CLI::IsMember(EnumChoices<SequenceFormat>()))
      ->capture_default_str();
  cmd->add_option("--min-depth", args->sheet.min_depth_m, "Depth of the first colour, m (0 with "
                  "--max-depth 0: the frame's range)");
  cmd->add_option("--max-depth", args->sheet.max_depth_m, "Depth of the last colour, m");
  cmd->add_option("--panel", args->panel,
                  "One figure instead of the sheet: superpixels (SLIC boundaries over the image, "
                  "thesis Fig. 4.1), mask (binary mask of --class, Fig. 4.2), segmented (labels in "
                  "class colours, Fig. 4.4), rgb")
      ->check(CLI::IsMember(EnumChoices<FramePanel>()));
  cmd->add_option("--segmentation", args->segmentation,
                  "Labels of mask/segmented: colour_threshold (the thesis' HSV threshold, with "
                  "--class and --background-class), sequence or ground_truth")
      ->check(CLI::IsMember(std::vector<std::string>{EnumName(SegmentationSource::kColourThreshold),
                                                   EnumName(SegmentationSource::kSequence),
                                                   EnumName(SegmentationSource::kGroundTruth)}))
      ->capture_default_str();
  cmd->add_option("--class", args->object_class, "Class of interest (mask; colour threshold)");
  cmd->add_option("--background-class", args->background_class,
                  "Colour threshold: class of the pixels outside the thresholds");
  cmd->add_option("--grid-size-px", args->grid_size_px,
                  "superpixels: SLIC grid interval S in pixels (default: the surfel mapper's)")
      ->check(CLI::Range(2, 256));
  cmd->add_option("--scale", args->scale, "Output pixels per frame pixel (panels)")
      ->check(CLI::Range(1, 8))
      ->capture_default_str();
  cmd->callback([args, exit_code] { *exit_code = RunPreview(*args); });
}

}  // namespace reefmap::cli
