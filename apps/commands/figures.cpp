// reefmap figures <runs folder>: runtime, accuracy-against-resolution and per-class IoU charts
// (PNG + SVG) and map renders of every complete run below the folder.

#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "commands/commands.h"
#include "reefmap/experiments/figures.h"

namespace reefmap::cli {
namespace {

struct FiguresArgs {
  std::string runs;
  std::string out;
  std::string highlight_class;
  bool no_svg = false;
  bool no_renders = false;
  bool no_camera_path = false;
  int width = 1200;
  int height = 900;
  double elevation_deg = 45.0;
  double azimuth_deg = -120.0;
};

int RunFigures(const FiguresArgs& a) {
  FigureOptions options;
  options.out_dir = a.out;
  options.highlight_class = a.highlight_class;
  options.svg = !a.no_svg;
  options.renders = !a.no_renders;
  options.camera_path = !a.no_camera_path;
  options.view.width_px = a.width;
  options.view.height_px = a.height;
  options.view.elevation_deg = a.elevation_deg;
  options.view.azimuth_deg = a.azimuth_deg;
  options.view.Validate().WithContext("figures: ").ThrowIfError();
  const FigureReport report = WriteFigures(a.runs, options);
  for (const auto& file : report.written) std::cout << file.string() << "\n";
  std::cout << std::flush;
  for (const std::string& note : report.notes) std::cerr << "note: " << note << "\n";
  std::fprintf(stderr, "%zu figure files written\n", report.written.size());
  return kExitOk;
}

}  // namespace

void RegisterFigureCommand(CLI::App& app, int* exit_code) {
  auto a = std::make_shared<FiguresArgs>();
  CLI::App* cmd = app.add_subcommand(
      "figures", "Figures of every complete run below a folder: runtime, accuracy vs resolution, "
                 "per-class IoU (PNG + SVG) and map renders (PNG)");
  cmd->add_option("runs", a->runs, "Runs folder (e.g. runs/quickstart)")->required();
  cmd->add_option("--out", a->out, "Output folder (default: <runs folder>/figures)");
  cmd->add_option("--highlight-class", a->highlight_class,
                  "Also render every map with this class in its colour and the rest grey (default: "
                  "binary log-odds runs highlight their class of interest)");
  cmd->add_flag("--no-svg", a->no_svg, "PNG only");
  cmd->add_flag("--no-renders", a->no_renders, "Charts only, no map renders");
  cmd->add_flag("--no-camera-path", a->no_camera_path, "Map renders without the camera path");
  cmd->add_option("--width", a->width, "Map render width [px]")->check(CLI::Range(16, 16384))->capture_default_str();
  cmd->add_option("--height", a->height, "Map render height [px]")->check(CLI::Range(16, 16384))->capture_default_str();
  cmd->add_option("--elevation-deg", a->elevation_deg, "Render view: line of sight below the horizontal [deg]")
      ->check(CLI::Range(-89.0, 89.9))
      ->capture_default_str();
  cmd->add_option("--azimuth-deg", a->azimuth_deg, "Render view: camera direction around the up axis from +x [deg]")
      ->capture_default_str();
  cmd->callback([a, exit_code] { *exit_code = RunFigures(*a); });
}

}  // namespace reefmap::cli
