#pragma once
// OctoMap files for octovis: .bt (binary, maximum-likelihood occupancy only: every node is
// stored as free or occupied) and .ot (full: the log-odds of every node), plus the side export
// that keeps the OctoMap baseline's labels — the PLY of occupied voxel centres with labels
// (ply_io.h), since .ot/.bt of a plain OcTree cannot carry them.
//
// Files are written to a temporary path and renamed into place; errors throw InputError naming
// the file.

#include <filesystem>
#include <memory>

#include <octomap/OcTree.h>

#include "reefmap/core/baselines/octomap_mapper.h"

namespace reefmap {

// Format chosen by extension: ".bt" or ".ot"; any other extension is an error.
void WriteOctoMap(const std::filesystem::path& path, const octomap::OcTree& tree);

// Reads a .bt or .ot file holding an OcTree (an .ot of another tree type is an error).
std::unique_ptr<octomap::OcTree> ReadOctoMap(const std::filesystem::path& path);

// Where WriteOctoMapWithLabels put its two files.
struct OctoMapExportPaths {
  std::filesystem::path tree;    // the .bt / .ot itself
  std::filesystem::path labels;  // <stem>_labels.ply beside it: occupied voxel centres + labels
};

// Writes `tree` to `tree_path` and `labelled_voxels` to <stem>_labels.ply (what an OctoMap
// mapper hands to NativeOutputVisitor::OccupancyOctree).
OctoMapExportPaths WriteOctoMapWithLabels(const std::filesystem::path& tree_path,
                                          const octomap::OcTree& tree,
                                          const MapCloud& labelled_voxels);
// The same with mapper.tree() and mapper.ExportCloud().
OctoMapExportPaths WriteOctoMapWithLabels(const std::filesystem::path& tree_path,
                                          const OctoMapMapper& mapper);

}  // namespace reefmap
