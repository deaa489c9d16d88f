#include "reefmap/datasets/scenes/scene_classes.h"

#include <cassert>

namespace reefmap::scene_classes {

ClassInfo Info(std::uint16_t id) {
  switch (id) {
    case kSand: return {id, "sand", 222, 205, 160};
    case kRock: return {id, "rock", 110, 105, 100};
    case kCoralBranching: return {id, "coral_branching", 230, 120, 60};
    case kCoralMound: return {id, "coral_mound", 160, 190, 80};
    case kCoralTable: return {id, "coral_table", 200, 80, 160};
    case kDiver: return {id, "diver", 255, 230, 0};
    case kFloor: return {id, "floor", 150, 150, 150};
    case kWall: return {id, "wall", 230, 230, 220};
    case kFurniture: return {id, "furniture", 140, 90, 50};
    case kBlueObject: return {id, "blue_object", 30, 60, 230};
    case kOtherObject: return {id, "other_object", 220, 40, 40};
  }
  assert(false && "unknown scene class id");
  return {id, "class_" + std::to_string(id), 200, 200, 200};
}

ClassList ListOf(std::initializer_list<std::uint16_t> ids) {
  ClassList list;
  for (std::uint16_t id : ids) list.Add(Info(id));
  return list;
}

}  // namespace reefmap::scene_classes
