#include "reefmap/datasets/map_io/pcd_io.h"

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>

#include "map_io/atomic_write.h"
#include "reefmap/core/status.h"

namespace reefmap {
namespace {

struct FieldSpec {
  const char* name;
  std::uint8_t datatype;  // pcl::PCLPointField::FLOAT32 / UINT16
  int size;
};

constexpr FieldSpec kFields[] = {
    {"x", pcl::PCLPointField::FLOAT32, 4},        {"y", pcl::PCLPointField::FLOAT32, 4},
    {"z", pcl::PCLPointField::FLOAT32, 4},        {"normal_x", pcl::PCLPointField::FLOAT32, 4},
    {"normal_y", pcl::PCLPointField::FLOAT32, 4}, {"normal_z", pcl::PCLPointField::FLOAT32, 4},
    {"radius", pcl::PCLPointField::FLOAT32, 4},   {"confidence", pcl::PCLPointField::FLOAT32, 4},
    {"entropy", pcl::PCLPointField::FLOAT32, 4},  {"weight", pcl::PCLPointField::FLOAT32, 4},
    {"rgb", pcl::PCLPointField::FLOAT32, 4},      {"label", pcl::PCLPointField::UINT16, 2},
};

// Values of element e in kFields order; rgb is PCL's packed float.
void Pack(const MapElement& e, unsigned char* out) {
  float f[11] = {e.p_W.x(),  e.p_W.y(),    e.p_W.z(), e.n_W.x(), e.n_W.y(), e.n_W.z(),
                 e.radius_m, e.confidence, e.entropy, e.weight,  0.0f};
  const std::uint32_t rgb =
      (static_cast<std::uint32_t>(e.r) << 16) | (static_cast<std::uint32_t>(e.g) << 8) | e.b;
  std::memcpy(&f[10], &rgb, 4);
  std::memcpy(out, f, sizeof(f));
  std::memcpy(out + sizeof(f), &e.label, 2);
}

}  // namespace

void WriteCloudPcd(const std::filesystem::path& path, const MapCloud& cloud) {
  pcl::PCLPointCloud2 pc;
  std::uint32_t offset = 0;
  for (const FieldSpec& spec : kFields) {
    pcl::PCLPointField field;
    field.name = spec.name;
    field.offset = offset;
    field.datatype = spec.datatype;
    field.count = 1;
    pc.fields.push_back(field);
    offset += spec.size;
  }
  pc.point_step = offset;
  pc.width = static_cast<std::uint32_t>(cloud.elements.size());
  pc.height = 1;
  pc.is_dense = true;
  pc.row_step = pc.point_step * pc.width;
  pc.data.resize(static_cast<std::size_t>(pc.row_step));
  for (std::size_t i = 0; i < cloud.elements.size(); ++i) {
    Pack(cloud.elements[i], pc.data.data() + i * pc.point_step);
  }
  map_io::WriteAtomically(path, [&](const std::filesystem::path& tmp) {
    pcl::PCDWriter writer;
    if (writer.writeBinary(tmp.string(), pc) != 0) {
      throw InputError(path.string() + ": PCL could not write the PCD file");
    }
  });
}

MapCloud ReadCloudPcd(const std::filesystem::path& path) {
  const std::string name = path.string();
  if (!std::filesystem::exists(path)) throw InputError(name + ": no such file");
  pcl::PCLPointCloud2 pc;
  pcl::PCDReader reader;
  if (reader.read(name, pc) != 0) throw InputError(name + ": PCL could not read the PCD file");

  auto find = [&](const char* field_name, std::uint8_t datatype) -> int {
    for (const auto& f : pc.fields) {
      if (f.name == field_name) {
        if (f.datatype != datatype) {
          throw InputError(name + ": field '" + field_name + "' has an unexpected type");
        }
        return static_cast<int>(f.offset);
      }
    }
    return -1;
  };
  int offsets[12];
  for (int i = 0; i < 12; ++i) offsets[i] = find(kFields[i].name, kFields[i].datatype);
  if (offsets[0] < 0 || offsets[1] < 0 || offsets[2] < 0) {
    throw InputError(name + ": PCD has no float x y z fields");
  }
  const std::size_t n = static_cast<std::size_t>(pc.width) * pc.height;
  if (pc.data.size() < n * pc.point_step) throw InputError(name + ": PCD data is truncated");

  MapCloud cloud;
  cloud.elements.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char* p = pc.data.data() + i * pc.point_step;
    auto get = [&](int k, float fallback) {
      if (offsets[k] < 0) return fallback;
      float v;
      std::memcpy(&v, p + offsets[k], 4);
      return v;
    };
    MapElement& e = cloud.elements[i];
    e.p_W = Eigen::Vector3f(get(0, 0.0f), get(1, 0.0f), get(2, 0.0f));
    e.n_W = Eigen::Vector3f(get(3, 0.0f), get(4, 0.0f), get(5, 0.0f));
    e.radius_m = get(6, 0.0f);
    e.confidence = get(7, 0.0f);
    e.entropy = get(8, 0.0f);
    e.weight = get(9, 0.0f);
    if (offsets[10] >= 0) {
      std::uint32_t rgb;
      std::memcpy(&rgb, p + offsets[10], 4);
      e.r = static_cast<std::uint8_t>((rgb >> 16) & 0xFF);
      e.g = static_cast<std::uint8_t>((rgb >> 8) & 0xFF);
      e.b = static_cast<std::uint8_t>(rgb & 0xFF);
    }
    if (offsets[11] >= 0) std::memcpy(&e.label, p + offsets[11], 2);
    e.area_m2 = static_cast<float>(M_PI) * e.radius_m * e.radius_m;
  }
  return cloud;
}

}  // namespace reefmap
