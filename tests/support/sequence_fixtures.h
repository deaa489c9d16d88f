#pragma once
// Small sequences written by the tests themselves: writers for the TUM RGB-D and ICL-NUIM folder
// layouts (the real recordings are far too large for CI), frames from fixtures.h.

#include <filesystem>
#include <vector>

#include "support/fixtures.h"

namespace reefmap::testing {

struct TumFixtureOptions {
  std::size_t frames = 6;
  double rate_hz = 30.0;
  double depth_offset_s = 0.004;   // depth stamps lag rgb stamps by this much
  double jitter_s = 0.002;         // ± alternating jitter on depth stamps
  double gt_rate_hz = 100.0;       // ground-truth rate (poses at their own stamps)
  std::size_t extra_depth = 1;     // depth images with no rgb partner at the end
  int width = 64, height = 48;
};

// Writes a TUM RGB-D folder (rgb/, depth/, rgb.txt, depth.txt, groundtruth.txt) and returns
// the rgb stamps.
std::vector<double> WriteTumFixture(const std::filesystem::path& folder,
                                    const TumFixtureOptions& options = {});

// Writes an ICL-NUIM TUM-layout folder (rgb/, depth/, associations.txt, livingRoom0.gt.freiburg).
void WriteIclTumFixture(const std::filesystem::path& folder, std::size_t frames, int width,
                        int height);

// Writes an ICL-NUIM raw folder: scene_00_NNNN.png / .depth (Euclidean ray length of a plane
// at z = plane_z_m in metres) / .txt (cam_pos, cam_dir, cam_up).
void WriteIclRawFixture(const std::filesystem::path& folder, std::size_t frames, int width,
                        int height, double plane_z_m);

}  // namespace reefmap::testing
