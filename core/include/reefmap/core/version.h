#pragma once
// The version printed by `reefmap --version` and recorded in every sequence's provenance.

namespace reefmap {
inline constexpr const char* kReefmapVersion = "reefmap 0.1.0";
}  // namespace reefmap
