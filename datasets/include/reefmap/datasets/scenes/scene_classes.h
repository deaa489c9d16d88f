#pragma once
// Class ids shared by all procedural scenes, distinct across scenes so that a diver (or any
// object) can be merged into any scene without id clashes.

#include <cstdint>
#include <initializer_list>

#include "reefmap/core/class_list.h"

namespace reefmap::scene_classes {

inline constexpr std::uint16_t kSand = 0;
inline constexpr std::uint16_t kRock = 1;
inline constexpr std::uint16_t kCoralBranching = 2;
inline constexpr std::uint16_t kCoralMound = 3;
inline constexpr std::uint16_t kCoralTable = 4;
inline constexpr std::uint16_t kDiver = 5;
inline constexpr std::uint16_t kFloor = 10;
inline constexpr std::uint16_t kWall = 11;
inline constexpr std::uint16_t kFurniture = 12;
inline constexpr std::uint16_t kBlueObject = 13;
inline constexpr std::uint16_t kOtherObject = 14;

// Name and display colour of one of the ids above (programmer error for any other id).
ClassInfo Info(std::uint16_t id);
// ClassList of the given ids, in that order.
ClassList ListOf(std::initializer_list<std::uint16_t> ids);

}  // namespace reefmap::scene_classes
