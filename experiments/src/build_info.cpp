#include "reefmap/experiments/build_info.h"

#include "reefmap/core/version.h"

namespace reefmap {

std::string BuildIdentity() {
  return std::string(kReefmapVersion) + " (commit " + BuildCommit() + ")";
}

}  // namespace reefmap
