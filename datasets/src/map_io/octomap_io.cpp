#include "reefmap/datasets/map_io/octomap_io.h"

#include <fstream>
#include <string>

#include <octomap/AbstractOcTree.h>

#include "map_io/atomic_write.h"
#include "reefmap/core/status.h"
#include "reefmap/datasets/map_io/ply_io.h"

namespace reefmap {
namespace {

enum class OctoMapFormat { kBinary, kFull };

OctoMapFormat FormatOf(const std::filesystem::path& path) {
  const std::string ext = path.extension().string();
  if (ext == ".bt") return OctoMapFormat::kBinary;
  if (ext == ".ot") return OctoMapFormat::kFull;
  throw InputError(path.string() + ": unknown OctoMap extension '" + ext + "' (use .bt or .ot)");
}

}  // namespace

void WriteOctoMap(const std::filesystem::path& path, const octomap::OcTree& tree) {
  const OctoMapFormat format = FormatOf(path);
  map_io::WriteAtomically(path, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw InputError(path.string() + ": cannot open for writing");
    const bool ok = format == OctoMapFormat::kBinary ? tree.writeBinaryConst(out) : tree.write(out);
    out.close();
    if (!ok || !out) throw InputError(path.string() + ": writing the octree failed");
  });
}

std::unique_ptr<octomap::OcTree> ReadOctoMap(const std::filesystem::path& path) {
  const OctoMapFormat format = FormatOf(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open for reading");
  if (format == OctoMapFormat::kBinary) {
    auto tree = std::make_unique<octomap::OcTree>(0.1);  // the file header sets the resolution
    if (!tree->readBinary(in)) throw InputError(path.string() + ": not a valid .bt octree");
    return tree;
  }
  std::unique_ptr<octomap::AbstractOcTree> abstract(octomap::AbstractOcTree::read(in));
  if (!abstract) throw InputError(path.string() + ": not a valid .ot octree");
  auto* tree = dynamic_cast<octomap::OcTree*>(abstract.get());
  if (tree == nullptr) {
    throw InputError(path.string() + ": holds a " + abstract->getTreeType() +
                     ", expected an OcTree");
  }
  abstract.release();
  return std::unique_ptr<octomap::OcTree>(tree);
}

OctoMapExportPaths WriteOctoMapWithLabels(const std::filesystem::path& tree_path,
                                          const octomap::OcTree& tree,
                                          const MapCloud& labelled_voxels) {
  OctoMapExportPaths paths;
  paths.tree = tree_path;
  paths.labels = tree_path.parent_path() / (tree_path.stem().string() + "_labels.ply");
  WriteOctoMap(paths.tree, tree);
  WriteCloudPly(paths.labels, labelled_voxels);
  return paths;
}

OctoMapExportPaths WriteOctoMapWithLabels(const std::filesystem::path& tree_path,
                                          const OctoMapMapper& mapper) {
  return WriteOctoMapWithLabels(tree_path, mapper.tree(), mapper.ExportCloud());
}

}  // namespace reefmap
