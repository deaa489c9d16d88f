#pragma once
// Angle units. Options state angles in degrees (`_deg`); the maths works in radians (`_rad`).

namespace reefmap {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;  // radians per degree

}  // namespace reefmap
