#include "reefmap/datasets/scenes/mesh_import.h"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "reefmap/core/class_list.h"

namespace reefmap {
namespace {

std::uint8_t ToByte(float x) {
  return static_cast<std::uint8_t>(std::lround(std::clamp(x, 0.0f, 1.0f) * 255.0f));
}

std::string MaterialName(const aiScene& scene, unsigned index) {
  aiString name;
  if (index < scene.mNumMaterials &&
      scene.mMaterials[index]->Get(AI_MATKEY_NAME, name) == AI_SUCCESS && name.length > 0) {
    return name.C_Str();
  }
  return "material_" + std::to_string(index);
}

Rgb8 MaterialColor(const aiScene& scene, unsigned index) {
  aiColor4D c(0.78f, 0.78f, 0.78f, 1.0f);
  if (index < scene.mNumMaterials) scene.mMaterials[index]->Get(AI_MATKEY_COLOR_DIFFUSE, c);
  return {ToByte(c.r), ToByte(c.g), ToByte(c.b)};
}

}  // namespace

Status MeshFileOptions::Validate() const {
  if (path.empty()) return Status::Error("path must name a mesh file");
  if (!class_per_material && class_name.empty()) return Status::Error("class_name must not be empty");
  if (class_id == kUnknownClassId) return Status::Error("class_id must not be 65535 (unknown)");
  if (!std::isfinite(scale) || scale <= 0.0) return Status::Error("scale must be finite and > 0");
  if (!offset_m.allFinite()) return Status::Error("offset_m must be finite");
  return Status::Ok();
}

Scene ImportMeshFile(const MeshFileOptions& o) {
  o.Validate().WithContext("scene.mesh_file.").ThrowIfError();
  if (!std::filesystem::is_regular_file(o.path)) {
    throw InputError("mesh file '" + o.path + "' does not exist or is not a file");
  }
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(
      o.path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                  aiProcess_PreTransformVertices | aiProcess_SortByPType);
  if (scene == nullptr) {
    throw InputError("mesh file '" + o.path + "': cannot read: " + importer.GetErrorString());
  }

  Scene out;
  std::vector<int> class_of_material(std::max(1u, scene->mNumMaterials), -1);
  auto class_for = [&](unsigned material) -> std::uint16_t {
    if (!o.class_per_material) return o.class_id;
    int& slot = class_of_material[std::min<std::size_t>(material, class_of_material.size() - 1)];
    if (slot < 0) {
      const std::size_t k = out.classes.size();
      if (o.class_id + k >= kUnknownClassId) {
        throw InputError("mesh file '" + o.path + "': too many materials for class ids");
      }
      const Rgb8 c = MaterialColor(*scene, material);
      out.classes.Add({static_cast<std::uint16_t>(o.class_id + k), MaterialName(*scene, material),
                       c[0], c[1], c[2]});
      slot = static_cast<int>(o.class_id + k);
    }
    return static_cast<std::uint16_t>(slot);
  };

  const Eigen::Vector3f offset = o.offset_m.cast<float>();
  const float scale = static_cast<float>(o.scale);
  for (unsigned mi = 0; mi < scene->mNumMeshes; ++mi) {
    const aiMesh& mesh = *scene->mMeshes[mi];
    if (!(mesh.mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    const int base = static_cast<int>(out.mesh.vertices.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D& p = mesh.mVertices[v];
      out.mesh.vertices.push_back(scale * Eigen::Vector3f(p.x, p.y, p.z) + offset);
    }
    const std::uint16_t class_id = class_for(mesh.mMaterialIndex);
    const Rgb8 material_color = MaterialColor(*scene, mesh.mMaterialIndex);
    const aiColor4D* vertex_colors = mesh.HasVertexColors(0) ? mesh.mColors[0] : nullptr;
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;
      Rgb8 color = material_color;
      if (vertex_colors != nullptr) {
        aiColor4D sum(0, 0, 0, 0);
        for (int k = 0; k < 3; ++k) sum = sum + vertex_colors[face.mIndices[k]];
        color = {ToByte(sum.r / 3), ToByte(sum.g / 3), ToByte(sum.b / 3)};
      }
      out.mesh.AddTriangle(Eigen::Vector3i(base + static_cast<int>(face.mIndices[0]),
                                           base + static_cast<int>(face.mIndices[1]),
                                           base + static_cast<int>(face.mIndices[2])),
                           class_id, kNoInstanceId, color);
    }
  }
  if (out.mesh.empty()) throw InputError("mesh file '" + o.path + "' contains no triangles");
  if (!o.class_per_material) out.classes.Add({o.class_id, o.class_name, 200, 200, 200});
  out.mesh.Validate().WithContext("mesh file '" + o.path + "': ").ThrowIfError();
  return out;
}

}  // namespace reefmap
