#include "reefmap/core/mapping/mapper.h"

#include <cstdio>

namespace reefmap {

std::string MapperStats::BriefReport() const {
  char line[256];
  std::snprintf(line, sizeof(line),
                "%zu frames integrated, %zu rejected; %zu elements, %.2f MB (%zu bytes each)",
                frames_integrated, frames_rejected, num_elements, map_bytes / 1e6,
                bytes_per_element);
  std::string report = line;
  if (keyframes > 0) report += "; " + std::to_string(keyframes) + " keyframes";
  return report;
}

IntegrateResult Mapper::Integrate(const Frame& frame) {
  IntegrateResult result;
  result.status = frame.ValidateForIntegration(camera_);
  if (!result.status.ok()) return Counted(std::move(result));
  return Counted(DoIntegrate(frame));
}

IntegrateResult Mapper::Counted(IntegrateResult result) {
  ++(result.status.ok() ? frames_integrated_ : frames_rejected_);
  return result;
}

MapperStats Mapper::Stats() const {
  MapperStats stats = MapSize();
  stats.frames_integrated = frames_integrated_;
  stats.frames_rejected = frames_rejected_;
  stats.keyframes = KeyframeTrajectory().size();
  return stats;
}

}  // namespace reefmap
