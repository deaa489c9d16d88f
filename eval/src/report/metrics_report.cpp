#include "reefmap/eval/report/metrics_report.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <limits>

#include <nlohmann/json.hpp>

#include "reefmap/datasets/io/tum_files.h"

namespace reefmap {
namespace {

using nlohmann::json;

// Threshold key: the value in metres, shortest exact form ("0.01").
std::string ThresholdKey(double threshold_m) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%g", threshold_m);
  return buffer;
}

json ToJson(const DistributionStats& s) {
  return {{"count", s.count}, {"mean", s.mean},     {"std", s.std_dev}, {"rmse", s.rmse},
          {"min", s.min},     {"median", s.median}, {"p90", s.p90},     {"p95", s.p95},
          {"max", s.max}};
}

json ToJson(const GeometryResult& r) {
  json thresholds = json::object();
  for (const ThresholdScores& t : r.thresholds) {
    thresholds[ThresholdKey(t.threshold_m)] = {
        {"precision", t.precision},
        {"completeness", t.completeness},
        {"fscore", t.fscore},
        {"precision_centres", t.precision_centres},
        {"precision_extent", t.precision_extent},
        {"fscore_centres", t.fscore_centres},
        {"fscore_extent", t.fscore_extent}};
  }
  return {{"num_elements", r.num_elements},
          {"num_invalid_elements", r.num_invalid_elements},
          {"precision_elements",
           r.precision_elements == PrecisionElements::kExtent ? "extent" : "centres"},
          {"accuracy_m", ToJson(r.accuracy_m)},
          {"accuracy_centres_m", ToJson(r.accuracy_centres_m)},
          {"accuracy_extent_m", ToJson(r.accuracy_extent_m)},
          {"num_samples", r.num_samples},
          {"observed_area_m2", r.observed_area_m2},
          {"sample_density_per_m2", r.sample_density_per_m2},
          {"thresholds", thresholds}};
}

json ToJson(const ClassificationScores& s, const std::vector<std::string>& names) {
  const bool named = names.size() == s.per_class.size();
  const auto name = [&](std::size_t c) {
    return named ? names[c] : "class_" + std::to_string(c);
  };
  json per_class = json::object();
  json column_names = json::array();
  for (std::size_t c = 0; c < s.per_class.size(); ++c) {
    const ClassScores& k = s.per_class[c];
    per_class[name(c)] = {{"support", k.support},     {"predicted", k.predicted},
                          {"precision", k.precision}, {"recall", k.recall},
                          {"iou", k.iou},
                          {"false_positive", k.false_positive},
                          {"false_negative", k.false_negative}};
    column_names.push_back(name(c));
  }
  column_names.push_back("no_prediction");
  json rows = json::array();
  const ConfusionMatrix& m = s.confusion;
  for (std::size_t t = 0; t < m.num_classes(); ++t) {
    json row = json::array();
    for (std::size_t p = 0; p <= m.num_classes(); ++p) row.push_back(m.At(t, p));
    rows.push_back(row);
  }
  return {{"total", s.total},
          {"accuracy", s.accuracy},
          {"mean_iou", s.mean_iou},
          {"num_classes_in_gt", s.num_classes_in_gt},
          {"per_class", per_class},
          {"confusion", {{"columns", column_names}, {"rows", rows}}}};
}

json ToJson(const ClassificationScores& s, const ClassList& classes) {
  std::vector<std::string> names;
  for (const ClassInfo& c : classes.classes()) names.push_back(c.name);
  return ToJson(s, names);
}

json ToJson(const FusionGainResult& r) {
  return {{"num_frames", r.num_frames},
          {"num_pixels", r.num_pixels},
          {"num_truth_pixels", r.num_truth_pixels},
          {"coverage", r.coverage},
          {"frame_miou", r.frame.mean_iou},
          {"map_miou", r.map.mean_iou},
          {"gain", r.gain},
          {"frame", ToJson(r.frame, r.class_names)},
          {"map", ToJson(r.map, r.class_names)}};
}

json ToJson(const MapSemanticsResult& r, const ClassList& classes) {
  json unmatched_by_label = json::object();
  for (std::size_t c = 0; c < classes.size() && c < r.unmatched_area_m2_by_label.size(); ++c) {
    unmatched_by_label[classes[c].name] = r.unmatched_area_m2_by_label[c];
  }
  return {{"num_elements", r.num_elements},
          {"num_invalid_elements", r.num_invalid_elements},
          {"num_matched", r.num_matched},
          {"num_unmatched", r.num_unmatched},
          {"unmatched_area_m2", r.unmatched_area_m2},
          {"unmatched_area_m2_by_label", unmatched_by_label},
          {"num_unlisted_truth", r.num_unlisted_truth},
          {"per_element", ToJson(r.per_element, classes)},
          {"area_weighted", ToJson(r.area_weighted, classes)}};
}

json ToJson(const FrameSegmentationResult& r, const ClassList& classes) {
  return {{"num_frames", r.num_frames},
          {"num_pixels", r.num_pixels},
          {"num_ignored_pixels", r.num_ignored_pixels},
          {"per_pixel", ToJson(r.scores, classes)}};
}

json ToJson(const ClassAreaResult& r) {
  json per_class = json::object();
  for (const ClassAreaEntry& e : r.classes) {
    per_class[e.name] = {{"id", e.id},
                         {"map_area_m2", e.map_area_m2},
                         {"gt_area_m2", e.gt_area_m2},
                         {"error_m2", e.error_m2},
                         {"abs_error_m2", e.abs_error_m2},
                         {"relative_error", e.relative_error},
                         {"map_fraction", e.map_fraction},
                         {"gt_fraction", e.gt_fraction}};
  }
  return {{"map_labelled_area_m2", r.map_labelled_area_m2},
          {"map_unlabelled_area_m2", r.map_unlabelled_area_m2},
          {"gt_observed_area_m2", r.gt_observed_area_m2},
          {"mean_relative_error", r.mean_relative_error},
          {"per_class", per_class}};
}

json ToJson(const RuntimeResult& r) {
  json stages = json::object();
  for (const StageRuntime& s : r.stages) {
    stages[s.stage] = {
        {"num_frames", s.num_frames}, {"ms", ToJson(s.ms)}, {"cpu_ms", ToJson(s.cpu_ms)}};
  }
  return {{"num_frames", r.num_frames},
          {"frame_ms", ToJson(r.frame_ms)},
          {"frame_cpu_ms", ToJson(r.frame_cpu_ms)},
          {"total_time_s", r.total_time_s},
          {"frames_per_second", r.frames_per_second},
          {"map_bytes", r.map_bytes},
          {"num_elements", r.num_elements},
          {"bytes_per_element", r.bytes_per_element},
          {"peak_rss_bytes",
           r.peak_rss_bytes < 0 ? json(nullptr) : json(r.peak_rss_bytes)},
          {"stages", stages}};
}

json ToJson(const AteResult& r) {
  const std::array<double, 7> tum = ToTum(r.T_gt_est);
  return {{"num_pairs", r.num_pairs},
          {"alignment", EnumName(r.alignment)},
          {"scale", r.scale},
          {"T_gt_est_tum", tum},
          {"translation_error_m", ToJson(r.translation_error_m)}};
}

json ToJson(const RpeResult& r) {
  return {{"num_pairs", r.num_pairs},
          {"translation_error_m", ToJson(r.translation_error_m)},
          {"rotation_error_deg", ToJson(r.rotation_error_deg)}};
}

json ToJson(const InputReport& r) {
  json map = {{"file", r.map_file},
              {"format", r.map_format},
              {"kind", r.map_kind},
              {"num_file_elements", r.num_file_elements},
              {"num_elements", r.num_elements},
              {"fields_found", r.fields_found},
              {"fields_ignored", r.fields_ignored},
              {"median_distance_m", r.median_distance_m}};
  if (r.map_kind == "mesh") {
    map["num_faces"] = r.num_faces;
    map["area_m2"] = r.mesh_area_m2;
    map["sample_density_per_m2"] = r.mesh_sample_density_per_m2;
  }
  if (r.point_area_m2 > 0.0) map["point_area_m2"] = r.point_area_m2;
  json labels = {{"field", r.label_field},
                 {"on", r.labels_on},
                 {"class_map", r.class_map},
                 {"num_labelled", r.num_labelled},
                 {"num_ignored", r.num_ignored_labels},
                 {"num_unmapped", r.num_unmapped_labels}};
  json j = {{"map", map}, {"labels", labels}, {"warnings", r.warnings}};
  if (!r.trajectory_file.empty()) {
    j["trajectory"] = {{"file", r.trajectory_file},
                       {"num_poses", r.num_trajectory_poses},
                       {"time_offset_s", r.trajectory_time_offset_s}};
  }
  return j;
}

json ToJson(const TrackingErrorResult& r) {
  return {{"num_samples", r.num_samples},
          {"rmse_m", r.rmse_m},
          {"mean_m", r.mean_m},
          {"max_abs_m", r.max_abs_m}};
}

json ToJson(const NavigationMetrics& n) {
  json j = json::object();
  if (n.altitude) j["altitude_error"] = ToJson(*n.altitude);
  if (n.following_distance) j["following_distance_error"] = ToJson(*n.following_distance);
  if (n.diver_in_view_fraction) j["diver_in_view_fraction"] = *n.diver_in_view_fraction;
  return j;
}

// JSON pointer escaping (RFC 6901): '~' → "~0", '/' → "~1".
std::string EscapePointerToken(const std::string& key) {
  std::string out;
  for (char ch : key) {
    if (ch == '~') {
      out += "~0";
    } else if (ch == '/') {
      out += "~1";
    } else {
      out += ch;
    }
  }
  return out;
}

// Own recursion rather than json::flatten(), which turns empty objects into null leaves.
void FlattenNumbers(const json& j, const std::string& pointer,
                    std::vector<std::pair<std::string, double>>* out) {
  if (j.is_number()) {
    out->emplace_back(pointer, j.get<double>());
  } else if (j.is_null()) {
    out->emplace_back(pointer, std::numeric_limits<double>::quiet_NaN());
  } else if (j.is_object()) {
    for (const auto& [key, value] : j.items()) {
      FlattenNumbers(value, pointer + "/" + EscapePointerToken(key), out);
    }
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) {
      FlattenNumbers(j[i], pointer + "/" + std::to_string(i), out);
    }
  }
}

}  // namespace

std::string MetricsToJson(const MetricsReport& report) {
  json j = json::object();
  if (report.geometry) j["geometry"] = ToJson(*report.geometry);
  if (report.map_semantics) j["map_semantics"] = ToJson(*report.map_semantics, report.classes);
  if (report.frame_segmentation) {
    j["frame_segmentation"] = ToJson(*report.frame_segmentation, report.classes);
  }
  if (report.fusion) j["fusion"] = ToJson(*report.fusion);
  if (report.class_area) j["class_area"] = ToJson(*report.class_area);
  if (report.runtime) j["runtime"] = ToJson(*report.runtime);
  if (report.ate_input) j["ate_input"] = ToJson(*report.ate_input);
  if (report.ate) j["ate"] = ToJson(*report.ate);
  if (report.rpe) j["rpe"] = ToJson(*report.rpe);
  if (report.navigation) j["navigation"] = ToJson(*report.navigation);
  if (report.input) j["input"] = ToJson(*report.input);
  return j.dump(2) + "\n";
}

void WriteMetricsJson(const std::filesystem::path& file, const MetricsReport& report) {
  WriteFileAtomically(file, MetricsToJson(report));
}

std::vector<std::pair<std::string, double>> FlattenMetricsJson(const std::string& json_text,
                                                               const std::string& source) {
  json j;
  try {
    j = json::parse(json_text);
  } catch (const json::parse_error& e) {
    throw InputError(source + ": not valid JSON: " + e.what());
  }
  std::vector<std::pair<std::string, double>> values;
  FlattenNumbers(j, "", &values);
  std::sort(values.begin(), values.end());
  return values;
}

}  // namespace reefmap
