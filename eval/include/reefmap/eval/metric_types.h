#pragma once
// The run-time choices of the evaluation, each an enum with its string name.
//
// Every enum ↔ string pair of eval/ lives here and only here, so configs never hand-parse names:
//   TrajectoryAlignment  none | se3 | sim3
//   RpeDeltaUnit         frames | seconds
//   RpePairing           associated | evaluate_rpe
//   MetricDirection      lower_is_better | higher_is_better
//   TableFormat          md | tex | csv

#include <string>

#include "reefmap/core/status.h"

namespace reefmap {

// How an estimated trajectory is aligned to the ground truth before the ATE is computed.
enum class TrajectoryAlignment {
  kNone,  // "none": positions compared as they are
  kSE3,   // "se3": rotation + translation (Horn / Umeyama without scale), as evaluate_ate.py
  kSim3,  // "sim3": rotation + translation + scale (Umeyama), for monocular estimates
};

// What the RPE's delta counts.
enum class RpeDeltaUnit {
  kFrames,   // "frames": pairs (i, i + delta) of associated poses
  kSeconds,  // "seconds": pairs whose stamps are delta seconds apart (evaluate_rpe.py's "s")
};

// How RPE pairs are formed and the error composed (trajectory_metrics.h).
enum class RpePairing {
  kAssociated,   // "associated": pairs of associated poses, E = (Q_i⁻¹Q_j)⁻¹(P_i⁻¹P_j)
  kEvaluateRpe,  // "evaluate_rpe": evaluate_rpe.py --fixed_delta, E = (P_i⁻¹P_j)(Q_i⁻¹Q_j)⁻¹
};

// Which way a table column improves; the best value per column is printed in bold.
enum class MetricDirection {
  kLowerIsBetter,   // "lower_is_better": errors, times, memory
  kHigherIsBetter,  // "higher_is_better": completeness, IoU, F-score
};

// Output format of a results table.
enum class TableFormat {
  kMarkdown,  // "md"
  kLatex,     // "tex": booktabs
  kCsv,       // "csv": mean and std in separate columns, no markup
};

const char* TrajectoryAlignmentName(TrajectoryAlignment alignment);
const char* RpeDeltaUnitName(RpeDeltaUnit unit);
const char* RpePairingName(RpePairing pairing);
const char* MetricDirectionName(MetricDirection direction);
const char* TableFormatName(TableFormat format);

// Parse a name; unknown names return an error listing the valid ones.
Status ParseTrajectoryAlignment(const std::string& name, TrajectoryAlignment* alignment);
Status ParseRpeDeltaUnit(const std::string& name, RpeDeltaUnit* unit);
Status ParseRpePairing(const std::string& name, RpePairing* pairing);
Status ParseMetricDirection(const std::string& name, MetricDirection* direction);
Status ParseTableFormat(const std::string& name, TableFormat* format);

}  // namespace reefmap
