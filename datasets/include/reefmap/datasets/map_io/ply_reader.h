#pragma once
// A general PLY reader: ascii, binary_little_endian and binary_big_endian; every element with
// every property, scalar or list, of any PLY type, as doubles (exact for every PLY type but
// 64-bit integers, which PLY does not have). The map and mesh readers (ply_io.h, ply_mesh.h,
// map_file.h) take their fields from it by name.
//
// Errors throw InputError naming the file and the problem: not a PLY file, a header line it
// cannot parse (with its line number), an unknown type, an element count the file is too short
// to hold, a body that ends early or an ascii token that is not a number (with the element and
// item).

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace reefmap {

struct PlyProperty {
  std::string name;
  std::string type;          // value type as written ("float", "uchar", …)
  std::string count_type;    // list properties: the type of the length prefix; empty: scalar
  std::vector<double> values;               // scalar: one per item; list: all items' values
  std::vector<std::size_t> list_offsets;    // list: item i is values[offsets[i], offsets[i+1])

  bool is_list() const { return !count_type.empty(); }
};

struct PlyElement {
  std::string name;
  std::size_t count = 0;
  std::vector<PlyProperty> properties;

  // The property called `name`, or null.
  const PlyProperty* Find(const std::string& name) const;
};

struct PlyFile {
  std::string format;  // "ascii", "binary_little_endian" or "binary_big_endian"
  std::vector<std::string> comments;  // header comment lines, without "comment "
  std::vector<PlyElement> elements;   // in file order

  const PlyElement* Find(const std::string& name) const;
};

PlyFile ReadPlyFile(const std::filesystem::path& path);

}  // namespace reefmap
