#pragma once
// Every scene reefmap can build, listed in one visible place (no static registration).
//
// A SceneSpec holds the Options of exactly one scene kind; its name is the registry key used in
// scene spec files ("coral_reef", "indoor_room", …).

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "reefmap/datasets/scenes/coral_reef.h"
#include "reefmap/datasets/scenes/diver.h"
#include "reefmap/datasets/scenes/fault_scarp.h"
#include "reefmap/datasets/scenes/indoor_room.h"
#include "reefmap/datasets/scenes/mesh_import.h"
#include "reefmap/datasets/scenes/seabed.h"

namespace reefmap {

using SceneSpec = std::variant<FlatSeabedOptions, SinusoidalSeabedOptions, CoralReefOptions,
                               IndoorRoomOptions, FaultScarpOptions, DiverOptions, MeshFileOptions>;

struct SceneEntry {
  std::string name;         // registry key, e.g. "coral_reef"
  std::string description;  // one line for `reefmap info` and error messages
  SceneSpec defaults;       // the scene's Options with their defaults
};

// All scenes, in a fixed order.
const std::vector<SceneEntry>& SceneCatalog();

// The default spec of scene `name`; throws InputError listing the known names if unknown.
SceneSpec DefaultSceneSpec(const std::string& name);

// Registry key of the kind held by `spec`.
std::string SceneName(const SceneSpec& spec);

// Validates and builds; throws InputError naming the field ("scene.coral_reef.cell_m …").
Scene BuildScene(const SceneSpec& spec, std::uint64_t seed);

}  // namespace reefmap
