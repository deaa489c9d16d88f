#include "reefmap/eval/metric_types.h"

#include <array>
#include <utility>

namespace reefmap {
namespace {

template <typename E, std::size_t N>
const char* NameOf(const std::array<std::pair<E, const char*>, N>& table, E value) {
  for (const auto& [e, name] : table) {
    if (e == value) return name;
  }
  return "unknown";
}

template <typename E, std::size_t N>
Status ParseName(const std::array<std::pair<E, const char*>, N>& table, const char* what,
                 const std::string& name, E* value) {
  std::string valid;
  for (const auto& [e, n] : table) {
    if (name == n) {
      *value = e;
      return Status::Ok();
    }
    valid += valid.empty() ? n : std::string(", ") + n;
  }
  return Status::Error("unknown " + std::string(what) + " '" + name + "' (valid: " + valid + ")");
}

constexpr std::array<std::pair<TrajectoryAlignment, const char*>, 3> kAlignments{{
    {TrajectoryAlignment::kNone, "none"},
    {TrajectoryAlignment::kSE3, "se3"},
    {TrajectoryAlignment::kSim3, "sim3"},
}};
constexpr std::array<std::pair<RpeDeltaUnit, const char*>, 2> kDeltaUnits{{
    {RpeDeltaUnit::kFrames, "frames"},
    {RpeDeltaUnit::kSeconds, "seconds"},
}};
constexpr std::array<std::pair<RpePairing, const char*>, 2> kPairings{{
    {RpePairing::kAssociated, "associated"},
    {RpePairing::kEvaluateRpe, "evaluate_rpe"},
}};
constexpr std::array<std::pair<MetricDirection, const char*>, 2> kDirections{{
    {MetricDirection::kLowerIsBetter, "lower_is_better"},
    {MetricDirection::kHigherIsBetter, "higher_is_better"},
}};
constexpr std::array<std::pair<TableFormat, const char*>, 3> kFormats{{
    {TableFormat::kMarkdown, "md"},
    {TableFormat::kLatex, "tex"},
    {TableFormat::kCsv, "csv"},
}};

}  // namespace

const char* TrajectoryAlignmentName(TrajectoryAlignment alignment) {
  return NameOf(kAlignments, alignment);
}
const char* RpeDeltaUnitName(RpeDeltaUnit unit) { return NameOf(kDeltaUnits, unit); }
const char* RpePairingName(RpePairing pairing) { return NameOf(kPairings, pairing); }
const char* MetricDirectionName(MetricDirection direction) {
  return NameOf(kDirections, direction);
}
const char* TableFormatName(TableFormat format) { return NameOf(kFormats, format); }

Status ParseTrajectoryAlignment(const std::string& name, TrajectoryAlignment* alignment) {
  return ParseName(kAlignments, "trajectory alignment", name, alignment);
}
Status ParseRpeDeltaUnit(const std::string& name, RpeDeltaUnit* unit) {
  return ParseName(kDeltaUnits, "RPE delta unit", name, unit);
}
Status ParseRpePairing(const std::string& name, RpePairing* pairing) {
  return ParseName(kPairings, "RPE pairing", name, pairing);
}
Status ParseMetricDirection(const std::string& name, MetricDirection* direction) {
  return ParseName(kDirections, "metric direction", name, direction);
}
Status ParseTableFormat(const std::string& name, TableFormat* format) {
  return ParseName(kFormats, "table format", name, format);
}

}  // namespace reefmap
