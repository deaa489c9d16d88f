#pragma once
// `reefmap figures <runs folder>`: the figures of every complete run below a folder, written to
// <runs folder>/figures/ (or another folder), PNG and SVG:
//
//   runtime_<dataset>.png|svg                 frame time against frame index, one line per method
//                                             (mean over seeds per frame), from timings.csv
//   accuracy_vs_resolution_<dataset>.png|svg  mean accuracy against the swept voxel size
//                                             (options.resolution_m or options.voxel_size_m), one
//                                             line per method whose runs differ in nothing else
//   iou_<dataset>.png|svg                     per-class IoU (area-weighted, metrics.json), one bar
//                                             group per method, ± std over seeds
//   maps/<dataset>/<method>_seed<N>.png       the run's map.ply rendered in class colours with the
//                                             camera path
//   maps/<dataset>/<method>_seed<N>_<class>.png  the same with one class in its colour and the rest
//                                             grey (thesis Fig. 4.5): the --highlight-class, or
//                                             the class of interest of binary log-odds runs
//   <id>_semantic_surfels.png                 the first such highlight render of a surfel run, where
//                                             <id> is the experiment name without a "thesis_"
//                                             prefix (thesis_fig45 → fig45_semantic_surfels.png)
//
// Class names and colours come from the sequence the run mapped (config.resolved.yaml:
// dataset.sequence_folder/sequence.yaml); the camera path from the run's trajectory.tum if it
// has one, else from the sequence's ground truth (cut at max_frames). Figures that cannot be
// made (no sweep, no semantics, sequence folder gone) are skipped with a note.

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

#include "reefmap/core/class_list.h"
#include "reefmap/core/mapping/mapper.h"
#include "reefmap/eval/plot/plot.h"
#include "reefmap/eval/render_map/map_render.h"

namespace reefmap {

// One complete run folder and its resolved config.
struct RunRecord {
  std::filesystem::path folder;
  std::string experiment, dataset, method, mapper, seed;
  YAML::Node config;  // config.resolved.yaml
  // Where figures group it: the dataset, prefixed by "<experiment>/" when the folder holds
  // several experiments.
  std::string group;
};

// Every complete run below `runs_folder`, in (group, method, seed) order. Throws InputError when
// the folder does not exist or a config.resolved.yaml is unreadable.
std::vector<RunRecord> LoadRunRecords(const std::filesystem::path& runs_folder);

struct NamedLinePlot {
  std::string name;  // file stem, e.g. "runtime_room"
  LinePlot plot;
};

struct NamedBarChart {
  std::string name;
  BarChart chart;
};

// Frame time against frame index per group. Runs without a timings.csv are left out with a
// note; a malformed one is an InputError naming the file and line.
std::vector<NamedLinePlot> RuntimeFigures(const std::vector<RunRecord>& runs,
                                          std::vector<std::string>* notes);

// Mean accuracy [cm] against resolution [cm] per group, for methods swept over
// options.resolution_m or options.voxel_size_m (at least two values); none → a note.
std::vector<NamedLinePlot> ResolutionFigures(const std::vector<RunRecord>& runs,
                                             std::vector<std::string>* notes);

// Area-weighted per-class IoU [%] per group; groups without map semantics → a note.
std::vector<NamedBarChart> IouFigures(const std::vector<RunRecord>& runs,
                                      std::vector<std::string>* notes);

// The class list of the run's sequence; empty (with a note) when it cannot be read.
ClassList RunClasses(const RunRecord& run, std::vector<std::string>* notes);

// The class a run's binary semantics single out (semantics.binary_class_index into `classes`),
// or "" for other models.
std::string BinaryClassOfInterest(const RunRecord& run, const ClassList& classes);

// Camera positions along the run: trajectory.tum in the run folder, else the sequence's
// groundtruth.txt (cut at dataset.max_frames); empty (with a note) when neither exists.
std::vector<Eigen::Vector3d> RunCameraPath(const RunRecord& run, std::vector<std::string>* notes);

struct MapFigure {
  MapCloud cloud;                     // recoloured
  std::vector<MapPolyline3D> lines;   // the camera path, if any
  MapRenderOptions render;            // with title and legend
};

// Colours `cloud` by class (every class present in the legend; unknown labels dark grey) or,
// with `highlight_class`, that class in its colour and the rest grey. Without a class list,
// labels get palette colours and are named "class <id>". Throws InputError for a highlight
// class not in `classes`.
MapFigure MakeMapFigure(MapCloud cloud, const ClassList& classes,
                        const std::vector<Eigen::Vector3d>& camera_path,
                        const std::string& highlight_class, const std::string& title);

struct FigureOptions {
  std::filesystem::path out_dir;   // empty: <runs folder>/figures
  bool svg = true;                 // an SVG beside every PNG chart
  bool renders = true;             // map renders (the slow part)
  bool camera_path = true;
  // Every run also gets a render with this class highlighted; "" = only binary log-odds runs
  // (their class of interest).
  std::string highlight_class;
  ViewpointOptions view;           // size and direction of the map renders
};

struct FigureReport {
  std::vector<std::filesystem::path> written;
  std::vector<std::string> notes;  // figures skipped and why
};

// Writes every figure of the complete runs below `runs_folder`. Throws InputError when the folder
// does not exist or holds no complete run.
FigureReport WriteFigures(const std::filesystem::path& runs_folder, const FigureOptions& options);

}  // namespace reefmap
