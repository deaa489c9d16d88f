#include "reefmap/datasets/scenes/scene_registry.h"

namespace reefmap {
namespace {

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

}  // namespace

const std::vector<SceneEntry>& SceneCatalog() {
  // Order matches the alternatives of SceneSpec: SceneName() indexes this list by spec.index().
  static const std::vector<SceneEntry> catalog = {
      {"flat_seabed", "flat sand seabed (thesis terrain i)", FlatSeabedOptions{}},
      {"sinusoidal_seabed", "sinusoidal sand seabed (thesis terrain ii)", SinusoidalSeabedOptions{}},
      {"coral_reef", "fractal coral reef with a drop-off, sand, rock and three coral classes",
       CoralReefOptions{}},
      {"indoor_room", "room with furniture and blue objects (thesis Fig. 4.3)", IndoorRoomOptions{}},
      {"fault_scarp", "Bishop-like fault scarp climbing ~20 m", FaultScarpOptions{}},
      {"diver", "scuba diver alone (class diver), usually a dynamic object", DiverOptions{}},
      {"mesh_file", "mesh imported through assimp (PLY/OBJ/STL/…)", MeshFileOptions{}},
  };
  return catalog;
}

SceneSpec DefaultSceneSpec(const std::string& name) {
  std::string known;
  for (const SceneEntry& entry : SceneCatalog()) {
    if (entry.name == name) return entry.defaults;
    known += (known.empty() ? "" : ", ") + entry.name;
  }
  throw InputError("unknown scene '" + name + "' (known scenes: " + known + ")");
}

std::string SceneName(const SceneSpec& spec) {
  return SceneCatalog()[spec.index()].name;
}

Scene BuildScene(const SceneSpec& spec, std::uint64_t seed) {
  return std::visit(Overloaded{
                        [&](const FlatSeabedOptions& o) { return BuildFlatSeabed(o, seed); },
                        [&](const SinusoidalSeabedOptions& o) { return BuildSinusoidalSeabed(o, seed); },
                        [&](const CoralReefOptions& o) { return BuildCoralReef(o, seed); },
                        [&](const IndoorRoomOptions& o) { return BuildIndoorRoom(o, seed); },
                        [&](const FaultScarpOptions& o) { return BuildFaultScarp(o, seed); },
                        [&](const DiverOptions& o) { return BuildDiver(o, seed); },
                        [&](const MeshFileOptions& o) { return ImportMeshFile(o); },
                    },
                    spec);
}

}  // namespace reefmap
