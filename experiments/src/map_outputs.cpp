#include "reefmap/experiments/map_outputs.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "reefmap/datasets/map_io/octomap_io.h"
#include "reefmap/datasets/map_io/pcd_io.h"
#include "reefmap/datasets/map_io/ply_io.h"
#include "reefmap/experiments/experiment_config.h"

namespace reefmap {
namespace fs = std::filesystem;

namespace {

// Blue (0) → green (0.5) → red (1).
void Ramp(float t, MapElement* e) {
  t = std::clamp(t, 0.0f, 1.0f);
  const float r = std::clamp(2.0f * t - 1.0f, 0.0f, 1.0f);
  const float b = std::clamp(1.0f - 2.0f * t, 0.0f, 1.0f);
  const float g = 1.0f - r - b;
  e->r = static_cast<std::uint8_t>(std::lround(255.0f * r));
  e->g = static_cast<std::uint8_t>(std::lround(255.0f * g));
  e->b = static_cast<std::uint8_t>(std::lround(255.0f * b));
}

// Writes the native representations a mapper hands over into the output folder.
class NativeOutputWriter final : public NativeOutputVisitor {
 public:
  explicit NativeOutputWriter(const fs::path& folder) : folder_(folder) {}
  void OccupancyOctree(const octomap::OcTree& tree, const MapCloud& labelled_voxels) override {
    WriteOctoMapWithLabels(folder_ / "map.ot", tree, labelled_voxels);
  }

 private:
  fs::path folder_;
};

}  // namespace

void ColourCloud(const ClassList& classes, ColourBy colour_by, MapCloud* cloud) {
  const float max_entropy = classes.size() > 1 ? std::log(static_cast<float>(classes.size())) : 1.0f;
  for (MapElement& e : cloud->elements) {
    switch (colour_by) {
      case ColourBy::kRgb:
        break;
      case ColourBy::kLabel: {
        const auto index = classes.IndexOfId(e.label);
        if (index) {
          e.r = classes[*index].r;
          e.g = classes[*index].g;
          e.b = classes[*index].b;
        } else {
          e.r = e.g = e.b = 0;  // unknown: black
        }
        break;
      }
      case ColourBy::kConfidence:
        Ramp(e.confidence, &e);
        break;
      case ColourBy::kEntropy:
        Ramp(e.entropy / max_entropy, &e);
        break;
    }
  }
}

void CheckMapNotEmpty(const MapCloud& cloud) {
  if (cloud.elements.empty()) {
    throw InputError("the map is empty: no integrated frame produced a map element (is the depth "
                     "valid, and within the mapper's depth range?)");
  }
  std::size_t bad = 0;
  for (const MapElement& e : cloud.elements) bad += !(e.p_W.allFinite() && e.n_W.allFinite());
  if (bad > 0) {
    throw InputError(std::to_string(bad) + " of " + std::to_string(cloud.elements.size()) +
                     " map elements have non-finite coordinates (a pose or depth out of range?)");
  }
}

void WriteMapOutputs(const Mapper& mapper, const ClassList& classes, const fs::path& folder,
                     const MapOutputOptions& options) {
  MapCloud cloud = mapper.ExportCloud();
  CheckMapNotEmpty(cloud);
  ColourCloud(classes, options.colour_by, &cloud);
  WriteCloudPly(folder / "map.ply", cloud);
  if (options.pcd) WriteCloudPcd(folder / "map.pcd", cloud);
  if (options.mesh) {
    const MapMesh mesh = mapper.ExportMesh();
    if (!mesh.triangles.empty()) WriteMeshPly(folder / "map_mesh.ply", mesh);
  }
  NativeOutputWriter native(folder);
  mapper.VisitNativeOutputs(native);
  if (options.per_class) {
    std::map<std::uint16_t, MapCloud> by_class;
    for (const MapElement& e : cloud.elements) by_class[e.label].elements.push_back(e);
    fs::create_directories(folder / "classes");
    for (const auto& [id, part] : by_class) {
      const auto index = classes.IndexOfId(id);
      const std::string name = index ? classes[*index].name : "unknown";
      WriteCloudPly(folder / "classes" / (FolderSafe(name) + ".ply"), part);
    }
  }
}

}  // namespace reefmap
