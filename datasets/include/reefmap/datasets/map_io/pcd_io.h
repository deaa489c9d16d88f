#pragma once
// Binary PCD files of map clouds through PCL, for PCL tools (pcl_viewer) and CloudCompare.
//
// Fields: x y z normal_x normal_y normal_z radius confidence entropy weight (float), label
// (ushort), rgb (float with packed 8-bit r g b, PCL's convention). Written to a temporary file
// and renamed into place; errors throw InputError naming the file.

#include <filesystem>

#include "reefmap/core/mapping/mapper.h"

namespace reefmap {

void WriteCloudPcd(const std::filesystem::path& path, const MapCloud& cloud);

// Reads a PCD written by WriteCloudPcd, or any PCD with at least float x y z; other fields of
// the list above are read when present (float, or ushort for label).
MapCloud ReadCloudPcd(const std::filesystem::path& path);

}  // namespace reefmap
