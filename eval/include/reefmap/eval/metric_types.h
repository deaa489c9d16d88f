#pragma once
// The run-time choices of the evaluation, each an enum with its string name.
//
// Each enum's name table follows it (EnumName / ParseEnum in reefmap/core/enum_names.h):
//   TrajectoryAlignment  none | se3 | sim3
//   RpeDeltaUnit         frames | seconds
//   RpePairing           associated | evaluate_rpe
//   MetricDirection      lower_is_better | higher_is_better
//   TableFormat          md | tex | csv

#include "reefmap/core/enum_names.h"

namespace reefmap {

// How an estimated trajectory is aligned to the ground truth before the ATE is computed.
enum class TrajectoryAlignment {
  kNone,  // "none": positions compared as they are
  kSE3,   // "se3": rotation + translation (Horn / Umeyama without scale), as evaluate_ate.py
  kSim3,  // "sim3": rotation + translation + scale (Umeyama), for monocular estimates
};
template <>
struct EnumNames<TrajectoryAlignment> {
  static constexpr const char* kWhat = "trajectory alignment";
  static constexpr EnumNameEntry<TrajectoryAlignment> kTable[] = {
      {TrajectoryAlignment::kNone, "none"},
      {TrajectoryAlignment::kSE3, "se3"},
      {TrajectoryAlignment::kSim3, "sim3"},
  };
};

// What the RPE's delta counts.
enum class RpeDeltaUnit {
  kFrames,   // "frames": pairs (i, i + delta) of associated poses
  kSeconds,  // "seconds": pairs whose stamps are delta seconds apart (evaluate_rpe.py's "s")
};
template <>
struct EnumNames<RpeDeltaUnit> {
  static constexpr const char* kWhat = "RPE delta unit";
  static constexpr EnumNameEntry<RpeDeltaUnit> kTable[] = {
      {RpeDeltaUnit::kFrames, "frames"},
      {RpeDeltaUnit::kSeconds, "seconds"},
  };
};

// How RPE pairs are formed and the error composed (trajectory_metrics.h).
enum class RpePairing {
  kAssociated,   // "associated": pairs of associated poses, E = (Q_i⁻¹Q_j)⁻¹(P_i⁻¹P_j)
  kEvaluateRpe,  // "evaluate_rpe": evaluate_rpe.py --fixed_delta, E = (P_i⁻¹P_j)(Q_i⁻¹Q_j)⁻¹
};
template <>
struct EnumNames<RpePairing> {
  static constexpr const char* kWhat = "RPE pairing";
  static constexpr EnumNameEntry<RpePairing> kTable[] = {
      {RpePairing::kAssociated, "associated"},
      {RpePairing::kEvaluateRpe, "evaluate_rpe"},
  };
};

// Which way a table column improves; the best value per column is printed in bold.
enum class MetricDirection {
  kLowerIsBetter,   // "lower_is_better": errors, times, memory
  kHigherIsBetter,  // "higher_is_better": completeness, IoU, F-score
};
template <>
struct EnumNames<MetricDirection> {
  static constexpr const char* kWhat = "metric direction";
  static constexpr EnumNameEntry<MetricDirection> kTable[] = {
      {MetricDirection::kLowerIsBetter, "lower_is_better"},
      {MetricDirection::kHigherIsBetter, "higher_is_better"},
  };
};

// Output format of a results table.
enum class TableFormat {
  kMarkdown,  // "md"
  kLatex,     // "tex": booktabs
  kCsv,       // "csv": mean and std in separate columns, no markup
};
template <>
struct EnumNames<TableFormat> {
  static constexpr const char* kWhat = "table format";
  static constexpr EnumNameEntry<TableFormat> kTable[] = {
      {TableFormat::kMarkdown, "md"},
      {TableFormat::kLatex, "tex"},
      {TableFormat::kCsv, "csv"},
  };
};

}  // namespace reefmap
