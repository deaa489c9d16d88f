#pragma once
// An indoor test room like the thesis' Fig. 4.3: floor, four walls (open top), a table and a
// shelf, and free-standing box / cylinder / sphere objects, several of class "blue_object".
// Optional distractors are other_object objects whose colour lies close to a blue colour
// threshold's default band (hue 200–260°, saturation ≥ 0.4, value ≥ 0.15): teal (hue 194°),
// violet (263°) and a pale blue-grey (saturation 0.35) just outside it, a dark navy (value 0.35)
// inside it near its value floor. Under shading, highlights and camera noise parts of them
// cross the thresholds, as similar-coloured clutter does on camera images.

#include <cstdint>

#include "reefmap/core/status.h"
#include "reefmap/datasets/scenes/scene.h"

namespace reefmap {

struct IndoorRoomOptions {
  double size_x_m = 8.0;     // inner floor extent along x, centred at the origin
  double size_y_m = 6.0;     // inner floor extent along y, centred at the origin
  double wall_height_m = 3.0;  // height of the walls; the room has no ceiling
  double floor_cell_m = 0.25;  // floor grid spacing
  int blue_objects = 4;      // objects of class blue_object (coloured blue)
  int other_objects = 6;     // objects of class other_object in other colours
  int distractor_objects = 0;  // objects of class other_object in colours similar to blue
  double object_size_m = 0.5;  // typical object extent (each varies ±40 %)
  Status Validate() const;
};

// Every object, the table and the shelf has its own instance id (1…).
Scene BuildIndoorRoom(const IndoorRoomOptions& options, std::uint64_t seed);

}  // namespace reefmap
