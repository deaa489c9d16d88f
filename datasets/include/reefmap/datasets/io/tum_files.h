#pragma once
// TUM RGB-D text files: image index lists (`stamp path`), trajectories
// (`stamp tx ty tz qx qy qz qw`) and column files such as ICL-NUIM's associations.txt.
// Lines starting with '#' and blank lines are skipped. Every error names file and line.

#include <filesystem>
#include <string>
#include <vector>

#include "reefmap/core/geometry/se3.h"

namespace reefmap {

struct StampedPath {
  double stamp = 0.0;
  std::string path;  // as written in the file, relative to the sequence folder
};

struct StampedPose {
  double stamp = 0.0;
  SE3d T = SE3d::Identity();
};

// Splits every data line into whitespace-separated tokens; lines with fewer than `min_columns`
// tokens are an error naming file and line. `line_numbers` (optional) receives 1-based lines.
std::vector<std::vector<std::string>> ReadColumns(const std::filesystem::path& file,
                                                  std::size_t min_columns,
                                                  std::vector<int>* line_numbers = nullptr);

// Parses a number token; the error names file, line and column.
double ParseNumber(const std::string& token, const std::filesystem::path& file, int line,
                   const char* column);

// `stamp path` lines with strictly increasing stamps (duplicates and decreasing stamps are
// errors naming both lines).
std::vector<StampedPath> ReadTumIndex(const std::filesystem::path& file);

struct TrajectoryReadOptions {
  // Quaternions whose norm differs from 1 by more than this are rejected (TUM files carry
  // 4 decimals, so their norms are within ~1e-4 of 1).
  double max_quaternion_norm_error = 1e-2;
};

// Positions farther than this from the origin (in any coordinate) are rejected: nothing a camera
// records is 10,000 km away, and such values overflow lengths and float32 map coordinates.
inline constexpr double kMaxPositionM = 1e7;

// TUM trajectory with strictly increasing stamps, finite values and unit quaternions.
std::vector<StampedPose> ReadTumTrajectory(const std::filesystem::path& file,
                                           const TrajectoryReadOptions& options = {});

// Writes `stamp tx ty tz qx qy qz qw` lines atomically: stamps with 6 decimals and poses with 9,
// or with `full_precision` every number with 17 significant digits (ReadTumTrajectory then
// reproduces the stamps and ToTum(T) exactly).
void WriteTumTrajectory(const std::filesystem::path& file, const std::vector<StampedPose>& poses,
                        bool full_precision = false);

// Writes `stamp path` lines atomically, with a comment header.
void WriteTumIndex(const std::filesystem::path& file, const std::vector<StampedPath>& entries,
                   const std::string& header_comment);

// Writes `text` to `path` through a temporary file and a rename.
void WriteFileAtomically(const std::filesystem::path& path, const std::string& text);

}  // namespace reefmap
