#include "reefmap/datasets/map_io/pcd_io.h"

#include <cstdint>
#include <algorithm>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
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
  // PCL's own binary writer writes through a memory map: on a full disk that is a SIGBUS, not
  // an error. The format is simple enough to stream with checked writes.
  std::ostringstream header;
  header << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS";
  for (const FieldSpec& spec : kFields) header << ' ' << spec.name;
  header << "\nSIZE";
  for (const FieldSpec& spec : kFields) header << ' ' << spec.size;
  header << "\nTYPE";
  for (const FieldSpec& spec : kFields) {
    header << ' ' << (spec.datatype == pcl::PCLPointField::FLOAT32 ? 'F' : 'U');
  }
  header << "\nCOUNT";
  for (std::size_t i = 0; i < std::size(kFields); ++i) header << " 1";
  header << "\nWIDTH " << cloud.elements.size() << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS "
         << cloud.elements.size() << "\nDATA binary\n";
  std::size_t point_step = 0;
  for (const FieldSpec& spec : kFields) point_step += static_cast<std::size_t>(spec.size);
  map_io::WriteAtomically(path, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path.string() + ": cannot open for writing");
    const std::string text = header.str();
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    std::vector<unsigned char> chunk;
    constexpr std::size_t kPointsPerChunk = 4096;
    for (std::size_t first = 0; first < cloud.elements.size() && out; first += kPointsPerChunk) {
      const std::size_t n = std::min(kPointsPerChunk, cloud.elements.size() - first);
      chunk.resize(n * point_step);
      for (std::size_t i = 0; i < n; ++i) Pack(cloud.elements[first + i], chunk.data() + i * point_step);
      out.write(reinterpret_cast<const char*>(chunk.data()), static_cast<std::streamsize>(chunk.size()));
    }
    out.flush();
    if (!out) throw InputError(path.string() + ": write failed (is the disk full?)");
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
