#include "reefmap/experiments/figures.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "reefmap/core/status.h"
#include "reefmap/datasets/io/sequence_metadata.h"
#include "reefmap/datasets/io/tum_files.h"
#include "reefmap/datasets/map_io/ply_io.h"
#include "reefmap/eval/plot/canvas.h"
#include "reefmap/eval/stats/distribution_stats.h"
#include "reefmap/experiments/experiment_config.h"
#include "reefmap/experiments/mapper_registry.h"
#include "reefmap/experiments/run_store.h"

namespace reefmap {
namespace fs = std::filesystem;

namespace {

constexpr const char* kResolutionKeys[] = {"resolution_m", "voxel_size_m"};
constexpr Rgb kOtherGrey{175, 175, 175};
constexpr Rgb kUnknownGrey{60, 60, 60};
constexpr Rgb kPathGreen{0, 170, 0};

std::string Str(const YAML::Node& n, const std::string& fallback) {
  try {
    return n && n.IsScalar() ? n.as<std::string>() : fallback;
  } catch (const YAML::Exception&) {
    return fallback;
  }
}

long SeedNumber(const std::string& seed) {
  char* end = nullptr;
  const long v = std::strtol(seed.c_str(), &end, 10);
  return end != seed.c_str() && *end == '\0' ? v : 0;
}

// The mean over seeds, as the results table prints it.
double Mean(const std::vector<double>& v) { return SummariseOverSeeds(v).mean; }

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

// (frame, total_ms) rows of a timings.csv.
std::vector<std::pair<long, double>> ReadFrameTimes(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot open");
  std::string line;
  if (!std::getline(in, line)) throw InputError(file.string() + ": empty (expected a header line)");
  const std::vector<std::string> header = SplitCsvLine(line);
  const auto total_it = std::find(header.begin(), header.end(), "total_ms");
  if (header.empty() || header[0] != "frame" || total_it == header.end()) {
    throw InputError(file.string() + ":1: expected a header 'frame,…,total_ms'");
  }
  const std::size_t total_col = static_cast<std::size_t>(total_it - header.begin());
  std::vector<std::pair<long, double>> rows;
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    const std::vector<std::string> cells = SplitCsvLine(line);
    const std::string where = file.string() + ":" + std::to_string(number);
    if (cells.size() != header.size()) {
      throw InputError(where + ": " + std::to_string(cells.size()) + " cells, the header has " +
                       std::to_string(header.size()));
    }
    char* end = nullptr;
    const long frame = std::strtol(cells[0].c_str(), &end, 10);
    if (cells[0].empty() || *end != '\0') throw InputError(where + ": frame '" + cells[0] + "' is not an integer");
    const double total = std::strtod(cells[total_col].c_str(), &end);
    if (cells[total_col].empty() || *end != '\0' || !std::isfinite(total)) {
      throw InputError(where + ": total_ms '" + cells[total_col] + "' is not a number");
    }
    rows.emplace_back(frame, total);
  }
  return rows;
}

nlohmann::json ReadMetrics(const RunRecord& run) {
  const fs::path file = run.folder / "metrics.json";
  std::ifstream in(file);
  if (!in) return nlohmann::json();
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file.string() + ": not valid JSON (" + e.what() + ")");
  }
}

// The number at a JSON pointer, NaN when absent or null.
double NumberAt(const nlohmann::json& j, const std::string& pointer) {
  const nlohmann::json::json_pointer p(pointer);
  if (!j.contains(p)) return NAN;
  const nlohmann::json& v = j.at(p);
  return v.is_number() ? v.get<double>() : NAN;
}

std::string FileStem(const std::string& prefix, const std::string& group) {
  return prefix + "_" + FolderSafe(group);
}

void Note(std::vector<std::string>* notes, const std::string& text) {
  if (notes != nullptr) notes->push_back(text);
}

std::string ClassNames(const ClassList& classes) {
  std::string out;
  for (const ClassInfo& c : classes.classes()) out += (out.empty() ? "" : ", ") + c.name;
  return out.empty() ? "none" : out;
}

}  // namespace

std::vector<RunRecord> LoadRunRecords(const fs::path& runs_folder) {
  if (!fs::is_directory(runs_folder)) throw InputError(runs_folder.string() + ": runs folder not found");
  std::vector<RunRecord> runs;
  std::set<std::string> seen, experiments;
  for (const fs::path& folder : FindCompleteRuns(runs_folder)) {
    RunRecord r;
    r.folder = folder;
    r.config = LoadRunConfig(folder);
    r.experiment = Str(r.config["experiment"], "?");
    r.dataset = Str(r.config["dataset"]["name"], "?");
    r.method = Str(r.config["method"]["name"], "?");
    r.mapper = Str(r.config["method"]["mapper"], "?");
    r.seed = Str(r.config["seed"], "?");
    // The same run merged from two shard copies counts once.
    if (!seen.insert(r.experiment + "/" + r.dataset + "/" + r.method + "/" + r.seed).second) continue;
    experiments.insert(r.experiment);
    runs.push_back(std::move(r));
  }
  for (RunRecord& r : runs) r.group = experiments.size() > 1 ? r.experiment + "/" + r.dataset : r.dataset;
  std::sort(runs.begin(), runs.end(), [](const RunRecord& a, const RunRecord& b) {
    return std::make_tuple(a.group, a.method, SeedNumber(a.seed), a.seed) <
           std::make_tuple(b.group, b.method, SeedNumber(b.seed), b.seed);
  });
  return runs;
}

std::vector<NamedLinePlot> RuntimeFigures(const std::vector<RunRecord>& runs, std::vector<std::string>* notes) {
  // group → method → frame → total_ms over seeds
  std::map<std::string, std::map<std::string, std::map<long, std::vector<double>>>> times;
  for (const RunRecord& run : runs) {
    const fs::path file = run.folder / "timings.csv";
    if (!fs::exists(file)) {
      Note(notes, "runtime: " + run.folder.string() + " has no timings.csv, left out");
      continue;
    }
    auto& per_frame = times[run.group][run.method];
    for (const auto& [frame, ms] : ReadFrameTimes(file)) per_frame[frame].push_back(ms);
  }
  std::vector<NamedLinePlot> out;
  for (const auto& [group, methods] : times) {
    NamedLinePlot f;
    f.name = FileStem("runtime", group);
    f.plot.title = "Runtime per frame: " + group;
    f.plot.x_label = "frame index";
    f.plot.y_label = "frame time [ms]";
    f.plot.y_from_zero = true;
    for (const auto& [method, frames] : methods) {
      PlotSeries s;
      s.label = method;
      for (const auto& [frame, values] : frames) {
        s.x.push_back(static_cast<double>(frame));
        s.y.push_back(Mean(values));
      }
      f.plot.series.push_back(std::move(s));
    }
    if (std::any_of(f.plot.series.begin(), f.plot.series.end(), [](const PlotSeries& s) { return !s.x.empty(); })) {
      out.push_back(std::move(f));
    } else {
      Note(notes, "runtime: no frame timings for " + group);
    }
  }
  return out;
}

std::vector<NamedLinePlot> ResolutionFigures(const std::vector<RunRecord>& runs, std::vector<std::string>* notes) {
  struct Line {
    std::string label;
    std::map<double, std::vector<double>> accuracy_cm;  // resolution [cm] → over seeds
  };
  // group → (everything of the method but its resolution) → line
  std::map<std::string, std::map<std::string, Line>> lines;
  std::set<std::string> without_geometry;
  for (const RunRecord& run : runs) {
    const YAML::Node options = run.config["method"]["options"];
    if (!options || !options.IsMap()) continue;
    const char* key = nullptr;
    for (const char* k : kResolutionKeys) {
      if (options[k] && options[k].IsScalar()) {
        key = k;
        break;
      }
    }
    if (key == nullptr) continue;
    double resolution_m = NAN;
    try {
      resolution_m = options[key].as<double>();
    } catch (const YAML::Exception&) {
      continue;
    }
    YAML::Node rest = YAML::Clone(run.config["method"]);
    rest.remove("name");
    rest["options"].remove(key);
    const double accuracy_m = NumberAt(ReadMetrics(run), "/geometry/accuracy_m/mean");
    if (!std::isfinite(accuracy_m)) {
      without_geometry.insert(run.group);
      continue;
    }
    Line& line = lines[run.group][CanonicalYaml(rest)];
    // The sweep put "+<key>=<value>" into the method name; the line is the method without it.
    std::string label = std::regex_replace(run.method, std::regex(std::string("[+_]") + key + "=[^+]*"), "");
    if (label.empty()) label = run.mapper;
    if (line.label.empty()) line.label = label;
    // Rounded to 1e-6 cm: float options (0.0199999996) and their double twins are one resolution.
    line.accuracy_cm[std::round(resolution_m * 1e8) / 1e6].push_back(accuracy_m * 100.0);
  }
  std::vector<NamedLinePlot> out;
  for (const auto& [group, by_method] : lines) {
    NamedLinePlot f;
    f.name = FileStem("accuracy_vs_resolution", group);
    f.plot.title = "Accuracy against resolution: " + group;
    f.plot.x_label = "voxel size [cm]";
    f.plot.y_label = "accuracy (mean distance) [cm]";
    f.plot.y_from_zero = true;
    std::vector<std::pair<std::string, PlotSeries>> sorted;
    for (const auto& [key, line] : by_method) {
      if (line.accuracy_cm.size() < 2) continue;  // not swept
      PlotSeries s;
      s.label = line.label;
      s.dots = true;
      for (const auto& [res_cm, values] : line.accuracy_cm) {
        s.x.push_back(res_cm);
        s.y.push_back(Mean(values));
      }
      sorted.emplace_back(line.label, std::move(s));
    }
    std::sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (auto& [label, s] : sorted) f.plot.series.push_back(std::move(s));
    if (!f.plot.series.empty()) out.push_back(std::move(f));
  }
  std::set<std::string> plotted;
  for (const NamedLinePlot& f : out) plotted.insert(f.name);
  std::set<std::string> groups;
  for (const RunRecord& run : runs) groups.insert(run.group);
  for (const std::string& g : groups) {
    if (plotted.count(FileStem("accuracy_vs_resolution", g)) != 0) continue;
    Note(notes, "accuracy against resolution: no method of " + g +
                    (without_geometry.count(g) ? " has geometry metrics over a resolution sweep"
                                               : " sweeps options.resolution_m or options.voxel_size_m") +
                    ", skipped");
  }
  return out;
}

std::vector<NamedBarChart> IouFigures(const std::vector<RunRecord>& runs, std::vector<std::string>* notes) {
  struct GroupData {
    std::vector<std::string> class_order;  // of the sequence, when known
    std::map<std::string, std::map<std::string, std::vector<double>>> iou;  // method → class → %
    std::vector<std::string> methods;
  };
  std::map<std::string, GroupData> groups;
  for (const RunRecord& run : runs) {
    GroupData& g = groups[run.group];
    if (g.class_order.empty()) {
      const ClassList classes = RunClasses(run, nullptr);
      for (const ClassInfo& c : classes.classes()) g.class_order.push_back(c.name);
    }
    const nlohmann::json metrics = ReadMetrics(run);
    const nlohmann::json::json_pointer p("/map_semantics/area_weighted/per_class");
    if (!metrics.contains(p) || !metrics.at(p).is_object()) continue;
    if (g.iou.count(run.method) == 0) g.methods.push_back(run.method);
    auto& per_class = g.iou[run.method];
    for (const auto& [name, scores] : metrics.at(p).items()) {
      const double iou = scores.contains("iou") && scores["iou"].is_number() ? scores["iou"].get<double>() : NAN;
      if (std::isfinite(iou)) per_class[name].push_back(100.0 * iou);
    }
  }
  std::vector<NamedBarChart> out;
  for (const auto& [group, g] : groups) {
    if (g.iou.empty()) {
      Note(notes, "per-class IoU: no run of " + group + " has map semantics, skipped");
      continue;
    }
    // Classes of the sequence in its order, then any others the metrics name.
    std::vector<std::string> categories;
    std::set<std::string> named;
    for (const auto& [method, per_class] : g.iou) {
      for (const auto& [name, values] : per_class) named.insert(name);
    }
    for (const std::string& c : g.class_order) {
      if (named.erase(c) > 0) categories.push_back(c);
    }
    categories.insert(categories.end(), named.begin(), named.end());
    if (categories.empty()) {
      Note(notes, "per-class IoU: " + group + " has no class with a finite IoU, skipped");
      continue;
    }
    NamedBarChart f;
    f.name = FileStem("iou", group);
    f.chart.title = "Per-class IoU (area-weighted): " + group;
    f.chart.y_label = "IoU [%]";
    f.chart.categories = categories;
    bool several_seeds = false;
    for (const std::string& method : g.methods) {
      BarGroup bars;
      bars.label = method;
      for (const std::string& c : categories) {
        const auto it = g.iou.at(method).find(c);
        const std::vector<double> values = it == g.iou.at(method).end() ? std::vector<double>{} : it->second;
        const SeedSummary over_seeds = SummariseOverSeeds(values);
        bars.values.push_back(over_seeds.mean);
        bars.errors.push_back(over_seeds.std_dev);
        several_seeds = several_seeds || values.size() > 1;
      }
      f.chart.groups.push_back(std::move(bars));
    }
    if (!several_seeds) {
      for (BarGroup& bars : f.chart.groups) bars.errors.clear();
    }
    out.push_back(std::move(f));
  }
  return out;
}

ClassList RunClasses(const RunRecord& run, std::vector<std::string>* notes) {
  const std::string sequence = Str(run.config["dataset"]["sequence_folder"], "");
  const fs::path yaml = fs::path(sequence) / "sequence.yaml";
  if (sequence.empty() || !fs::exists(yaml)) {
    Note(notes, run.folder.string() + ": the sequence " + (sequence.empty() ? "(none recorded)" : sequence) +
                    " has no sequence.yaml: class names and colours unknown");
    return {};
  }
  try {
    return ReadSequenceMetadata(yaml).classes;
  } catch (const InputError& e) {
    Note(notes, std::string(e.what()) + ": class names and colours unknown");
    return {};
  }
}

std::string BinaryClassOfInterest(const RunRecord& run, const ClassList& classes) {
  const std::optional<std::size_t> index =
      BinaryClassIndex(run.config["method"]["semantics"], classes.size());
  return index ? classes[*index].name : "";
}

std::vector<Eigen::Vector3d> RunCameraPath(const RunRecord& run, std::vector<std::string>* notes) {
  fs::path file = run.folder / "trajectory.tum";
  const std::string sequence = Str(run.config["dataset"]["sequence_folder"], "");
  bool from_sequence = false;
  if (!fs::exists(file)) {
    from_sequence = true;
    file = fs::path(sequence) / "groundtruth.txt";
    if (!sequence.empty() && !fs::exists(file) && fs::is_directory(sequence)) {
      for (const auto& entry : fs::directory_iterator(sequence)) {  // ICL-NUIM, TUM layout
        const std::string name = entry.path().filename().string();
        if (name.size() > 12 && name.compare(name.size() - 12, 12, ".gt.freiburg") == 0) file = entry.path();
      }
    }
    if (sequence.empty() || !fs::exists(file)) {
      Note(notes, run.folder.string() + ": no trajectory.tum and no ground truth in the sequence " +
                      (sequence.empty() ? "(none recorded)" : sequence) + ": no camera path");
      return {};
    }
  }
  std::vector<Eigen::Vector3d> path;
  try {
    std::vector<StampedPose> poses = ReadTumTrajectory(file);
    const std::size_t max_frames = run.config["dataset"]["max_frames"].as<std::size_t>(0);
    const fs::path rgb = fs::path(sequence) / "rgb.txt";
    if (from_sequence && max_frames > 0 && fs::exists(rgb)) {
      const std::vector<StampedPath> frames = ReadTumIndex(rgb);
      if (frames.size() > max_frames) {
        const double last = frames[max_frames - 1].stamp + 1e-6;
        poses.erase(std::remove_if(poses.begin(), poses.end(), [&](const StampedPose& p) { return p.stamp > last; }),
                    poses.end());
      }
    }
    for (const StampedPose& p : poses) path.push_back(p.T.translation());
  } catch (const InputError& e) {
    Note(notes, std::string(e.what()) + ": no camera path");
    return {};
  }
  return path;
}

MapFigure MakeMapFigure(MapCloud cloud, const ClassList& classes, const std::vector<Eigen::Vector3d>& camera_path,
                        const std::string& highlight_class, const std::string& title) {
  MapFigure f;
  f.render.title = title;
  const auto paint = [](MapElement& e, Rgb c) {
    e.r = c.r;
    e.g = c.g;
    e.b = c.b;
  };
  if (!highlight_class.empty()) {
    const auto index = classes.IndexOfName(highlight_class);
    if (!index) {
      throw InputError("highlight class '" + highlight_class + "' is not a class of the sequence (classes: " +
                       ClassNames(classes) + ")");
    }
    const ClassInfo& h = classes[*index];
    const Rgb colour{h.r, h.g, h.b};
    for (MapElement& e : cloud.elements) paint(e, e.label == h.id ? colour : kOtherGrey);
    f.render.legend.push_back({h.name, colour, false});
    f.render.legend.push_back({"other classes", kOtherGrey, false});
  } else {
    std::set<std::uint16_t> present;
    bool unknown = false;
    for (MapElement& e : cloud.elements) {
      const auto index = classes.IndexOfId(e.label);
      if (index) {
        paint(e, {classes[*index].r, classes[*index].g, classes[*index].b});
        present.insert(e.label);
      } else if (classes.empty() && e.label != kUnknownClassId) {
        paint(e, SeriesColour(e.label));
        present.insert(e.label);
      } else {
        paint(e, kUnknownGrey);
        unknown = true;
      }
    }
    if (classes.empty()) {
      for (std::uint16_t id : present) f.render.legend.push_back({"class " + std::to_string(id), SeriesColour(id), false});
    } else {
      for (const ClassInfo& c : classes.classes()) {
        if (present.count(c.id) != 0) f.render.legend.push_back({c.name, {c.r, c.g, c.b}, false});
      }
    }
    if (unknown) f.render.legend.push_back({"unknown", kUnknownGrey, false});
  }
  if (!camera_path.empty()) {
    MapPolyline3D line;
    line.points_W = camera_path;
    line.colour = kPathGreen;
    line.width_px = 2.5;
    f.lines.push_back(std::move(line));
    f.render.legend.push_back({"camera path", kPathGreen, true});
  }
  f.cloud = std::move(cloud);
  return f;
}

FigureReport WriteFigures(const fs::path& runs_folder, const FigureOptions& options) {
  const std::vector<RunRecord> runs = LoadRunRecords(runs_folder);
  if (runs.empty()) {
    throw InputError(runs_folder.string() + ": no complete run (a folder with run.json) below this folder");
  }
  FigureReport report;
  std::vector<std::string>* notes = &report.notes;

  // Class lists once per run; a --highlight-class no run knows is an error before anything is written.
  std::vector<ClassList> classes;
  for (const RunRecord& run : runs) classes.push_back(RunClasses(run, options.renders ? notes : nullptr));
  if (options.renders && !options.highlight_class.empty() &&
      std::none_of(classes.begin(), classes.end(),
                   [&](const ClassList& c) { return c.IndexOfName(options.highlight_class).has_value(); })) {
    std::set<std::string> known;
    for (const ClassList& c : classes) {
      for (const ClassInfo& k : c.classes()) known.insert(k.name);
    }
    std::string list;
    for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
    throw InputError("--highlight-class '" + options.highlight_class + "': no run's sequence has this class (known: " +
                     (list.empty() ? "none" : list) + ")");
  }

  const fs::path out = options.out_dir.empty() ? runs_folder / "figures" : options.out_dir;
  fs::create_directories(out);
  const auto write_plot = [&](const NamedLinePlot& f) {
    WriteLinePlot(f.plot, out / (f.name + ".png"));
    report.written.push_back(out / (f.name + ".png"));
    if (options.svg) {
      WriteLinePlot(f.plot, out / (f.name + ".svg"));
      report.written.push_back(out / (f.name + ".svg"));
    }
  };
  for (const NamedLinePlot& f : RuntimeFigures(runs, notes)) write_plot(f);
  for (const NamedLinePlot& f : ResolutionFigures(runs, notes)) write_plot(f);
  for (const NamedBarChart& f : IouFigures(runs, notes)) {
    WriteBarChart(f.chart, out / (f.name + ".png"));
    report.written.push_back(out / (f.name + ".png"));
    if (options.svg) {
      WriteBarChart(f.chart, out / (f.name + ".svg"));
      report.written.push_back(out / (f.name + ".svg"));
    }
  }
  if (!options.renders) return report;

  std::set<std::string> headline_written;  // experiments
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const RunRecord& run = runs[i];
    const fs::path ply = run.folder / "map.ply";
    if (!fs::exists(ply)) {
      Note(notes, "render: " + run.folder.string() + " has no map.ply");
      continue;
    }
    const MapCloud cloud = ReadCloudPly(ply);
    if (cloud.elements.empty()) {
      Note(notes, "render: " + ply.string() + " holds no map element, no render");
      continue;
    }
    const std::vector<Eigen::Vector3d> path =
        options.camera_path ? RunCameraPath(run, notes) : std::vector<Eigen::Vector3d>{};
    const fs::path folder = out / "maps" / FolderSafe(run.group);
    fs::create_directories(folder);
    const std::string stem = FolderSafe(run.method) + "_seed" + FolderSafe(run.seed);
    const std::string what = run.group + " / " + run.method + " / seed " + run.seed;

    const MapFigure by_class = MakeMapFigure(cloud, classes[i], path, "", what + ": classes");
    const MapView view = DefaultMapView(by_class.cloud, by_class.lines, options.view);
    const fs::path class_file = folder / (stem + ".png");
    WritePngAtomically(RenderMap(by_class.cloud, view, by_class.lines, by_class.render), class_file);
    report.written.push_back(class_file);

    std::string highlight = options.highlight_class;
    if (highlight.empty()) highlight = BinaryClassOfInterest(run, classes[i]);
    if (highlight.empty()) continue;
    if (!classes[i].IndexOfName(highlight)) {
      Note(notes, "render: the sequence of " + run.folder.string() + " has no class '" + highlight + "'");
      continue;
    }
    const std::string element = run.mapper == "surfel" ? "surfels" : "map elements";
    const MapFigure highlighted =
        MakeMapFigure(cloud, classes[i], path, highlight, what + ": " + highlight + " " + element);
    const cv::Mat image = RenderMap(highlighted.cloud, view, highlighted.lines, highlighted.render);
    const fs::path file = folder / (stem + "_" + FolderSafe(highlight) + ".png");
    WritePngAtomically(image, file);
    report.written.push_back(file);
    if (run.mapper == "surfel" && headline_written.insert(run.experiment).second) {
      std::string id = run.experiment;
      if (id.rfind("thesis_", 0) == 0 && id.size() > 7) id = id.substr(7);
      const fs::path headline = out / (FolderSafe(id) + "_semantic_surfels.png");
      WritePngAtomically(image, headline);
      report.written.push_back(headline);
    }
  }
  return report;
}

}  // namespace reefmap
