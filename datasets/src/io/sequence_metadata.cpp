#include "reefmap/datasets/io/sequence_metadata.h"

#include <cmath>
#include <sstream>

#include "io/yaml_util.h"
#include "reefmap/core/resource_limits.h"
#include "reefmap/datasets/config_dir.h"

namespace reefmap {
namespace {

using yaml_util::Get;
using yaml_util::GetOr;

PinholeCamera ParseCamera(const YAML::Node& node, const std::filesystem::path& file) {
  if (!node) throw InputError(file.string() + ": camera is required");
  CheckYamlKeys(node, {"fx", "fy", "cx", "cy", "width", "height"}, file, "camera.");
  PinholeCamera c;
  c.fx = Get<double>(node, "fx", file, "camera.");
  c.fy = Get<double>(node, "fy", file, "camera.");
  c.cx = Get<double>(node, "cx", file, "camera.");
  c.cy = Get<double>(node, "cy", file, "camera.");
  c.width = Get<int>(node, "width", file, "camera.");
  c.height = Get<int>(node, "height", file, "camera.");
  const Status s = c.Validate();
  if (!s.ok()) throw InputError(YamlWhere(file, node) + ": camera." + s.message());
  const Status size = CheckImageSizeLimit(c.width, c.height);
  if (!size.ok()) throw InputError(YamlWhere(file, node) + ": camera: " + size.message());
  return c;
}

ClassList ParseClasses(const YAML::Node& node, const std::filesystem::path& file) {
  ClassList classes;
  if (!node) return classes;
  if (!node.IsSequence()) throw InputError(YamlWhere(file, node) + ": classes must be a list");
  for (std::size_t i = 0; i < node.size(); ++i) {
    const YAML::Node c = node[i];
    const std::string ctx = "classes[" + std::to_string(i) + "].";
    CheckYamlKeys(c, {"id", "name", "colour"}, file, ctx);
    ClassInfo info;
    const int id = Get<int>(c, "id", file, ctx);
    if (id < 0 || id >= kUnknownClassId) {
      throw InputError(YamlWhere(file, c) + ": " + ctx + "id " + std::to_string(id) +
                       " is outside [0, " + std::to_string(kUnknownClassId - 1) + "]");
    }
    info.id = static_cast<std::uint16_t>(id);
    info.name = Get<std::string>(c, "name", file, ctx);
    if (c["colour"]) {
      const auto rgb = Get<std::vector<int>>(c, "colour", file, ctx);
      if (rgb.size() != 3) throw InputError(YamlWhere(file, c) + ": " + ctx + "colour needs 3 values");
      for (int v : rgb) {
        if (v < 0 || v > 255) throw InputError(YamlWhere(file, c) + ": " + ctx + "colour outside 0..255");
      }
      info.r = static_cast<std::uint8_t>(rgb[0]);
      info.g = static_cast<std::uint8_t>(rgb[1]);
      info.b = static_cast<std::uint8_t>(rgb[2]);
    }
    classes.Add(info);
  }
  const Status s = classes.Validate();
  if (!s.ok()) throw InputError(YamlWhere(file, node) + ": " + s.message());
  return classes;
}

double ParseDepthScale(const YAML::Node& root, const std::filesystem::path& file) {
  const double scale = GetOr<double>(root, "depth_scale", 5000.0, file, "");
  if (!(scale > 0.0) || !std::isfinite(scale)) {
    throw InputError(YamlWhere(file, root["depth_scale"]) + ": depth_scale must be positive");
  }
  return scale;
}

}  // namespace

Status SequenceMetadata::Validate() const {
  Status s = camera.Validate().WithContext("camera.");
  if (!s.ok()) return s;
  if (!(depth_scale > 0.0) || !std::isfinite(depth_scale)) {
    return Status::Error("depth_scale must be positive");
  }
  return classes.Validate();
}

SequenceMetadata ReadSequenceMetadata(const std::filesystem::path& file) {
  const YAML::Node root = LoadYamlFileStrict(file);
  if (!root.IsMap()) throw InputError(file.string() + ": expected a YAML mapping at the top level");
  CheckYamlKeys(root,
                       {"format", "version", "camera", "depth_scale", "classes", "scene_mesh",
                        "provenance"},
                       file, "");
  const std::string format = Get<std::string>(root, "format", file, "");
  if (format != "reefmap_sequence") {
    throw InputError(YamlWhere(file, root["format"]) + ": format is '" + format +
                     "', expected 'reefmap_sequence'");
  }
  const int version = Get<int>(root, "version", file, "");
  if (version != 1) {
    throw InputError(YamlWhere(file, root["version"]) + ": version " + std::to_string(version) +
                     " is not supported (this reefmap reads version 1)");
  }
  SequenceMetadata m;
  m.camera = ParseCamera(root["camera"], file);
  m.depth_scale = ParseDepthScale(root, file);
  m.classes = ParseClasses(root["classes"], file);
  m.scene_mesh = GetOr<std::string>(root, "scene_mesh", "", file, "");
  if (!m.scene_mesh.empty()) {
    // A file of the sequence: never an absolute path or one leading out of the folder.
    const std::filesystem::path mesh(m.scene_mesh);
    bool escapes = mesh.is_absolute() || mesh.has_root_name();
    for (const auto& part : mesh) escapes = escapes || part == "..";
    if (escapes) {
      throw InputError(YamlWhere(file, root["scene_mesh"]) + ": scene_mesh '" + m.scene_mesh +
                       "' must be a file inside the sequence folder (a relative path without '..')");
    }
  }
  if (const YAML::Node p = root["provenance"]) {
    if (!p.IsMap()) throw InputError(YamlWhere(file, p) + ": provenance must be a mapping");
    for (const auto& kv : p) {
      m.provenance[kv.first.as<std::string>()] =
          kv.second.IsScalar() ? kv.second.as<std::string>() : YAML::Dump(kv.second);
    }
  }
  return m;
}

std::string SequenceMetadataToYaml(const SequenceMetadata& m) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "format" << YAML::Value << "reefmap_sequence";
  out << YAML::Key << "version" << YAML::Value << 1;
  out << YAML::Key << "camera" << YAML::Value << YAML::Flow << YAML::BeginMap;
  out << YAML::Key << "fx" << YAML::Value << m.camera.fx;
  out << YAML::Key << "fy" << YAML::Value << m.camera.fy;
  out << YAML::Key << "cx" << YAML::Value << m.camera.cx;
  out << YAML::Key << "cy" << YAML::Value << m.camera.cy;
  out << YAML::Key << "width" << YAML::Value << m.camera.width;
  out << YAML::Key << "height" << YAML::Value << m.camera.height;
  out << YAML::EndMap;
  out << YAML::Key << "depth_scale" << YAML::Value << m.depth_scale;
  if (!m.classes.empty()) {
    out << YAML::Key << "classes" << YAML::Value << YAML::BeginSeq;
    for (const ClassInfo& c : m.classes.classes()) {
      out << YAML::Flow << YAML::BeginMap << YAML::Key << "id" << YAML::Value << c.id;
      out << YAML::Key << "name" << YAML::Value << c.name;
      out << YAML::Key << "colour" << YAML::Value << YAML::Flow << YAML::BeginSeq
          << static_cast<int>(c.r) << static_cast<int>(c.g) << static_cast<int>(c.b)
          << YAML::EndSeq << YAML::EndMap;
    }
    out << YAML::EndSeq;
  }
  if (!m.scene_mesh.empty()) out << YAML::Key << "scene_mesh" << YAML::Value << m.scene_mesh;
  if (!m.provenance.empty()) {
    out << YAML::Key << "provenance" << YAML::Value << YAML::BeginMap;
    for (const auto& [k, v] : m.provenance) out << YAML::Key << k << YAML::Value << v;
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

CameraPreset LoadCameraPreset(const std::string& name_or_file) {
  const std::filesystem::path file = ResolvePreset("cameras", name_or_file);
  const YAML::Node root = LoadYamlFileStrict(file);
  CheckYamlKeys(root, {"camera", "depth_scale", "distortion", "source", "notes"}, file, "");
  CameraPreset preset;
  preset.name = file.stem().string();
  preset.camera = ParseCamera(root["camera"], file);
  preset.depth_scale = ParseDepthScale(root, file);
  return preset;
}

}  // namespace reefmap
