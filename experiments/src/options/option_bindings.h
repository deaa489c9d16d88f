#pragma once
// Bind() functions naming the fields of every Options struct that configs can set
// (see options_binding.h). One place per struct; the YAML keys are the C++ field names.

#include "reefmap/core/baselines/octomap_mapper_options.h"
#include "reefmap/core/baselines/pixel_surfel_mapper.h"
#include "reefmap/core/baselines/voxel_mapper_options.h"
#include "reefmap/core/mapping/surfel_mapper.h"
#include "reefmap/core/semantics/semantic_options.h"
#include "reefmap/experiments/options_binding.h"
#ifdef REEFMAP_HAVE_OPEN3D
#include "reefmap/core/baselines/open3d_tsdf_mapper.h"
#endif

namespace reefmap {

void Bind(FieldBinder& b, SlicOptions& o);
void Bind(FieldBinder& b, SurfelFusionOptions& o);
void Bind(FieldBinder& b, SurfelPruningOptions& o);
void Bind(FieldBinder& b, KeyframeSelectionOptions& o);
void Bind(FieldBinder& b, LoopClosureOptions& o);
void Bind(FieldBinder& b, PoseGraphOptimizerOptions& o);
void Bind(FieldBinder& b, SurfelMapperOptions& o);
// The pixel-block fields and, at the same level, every SurfelMapperOptions field but superpixels.
void Bind(FieldBinder& b, PixelSurfelMapperOptions& o);
void Bind(FieldBinder& b, SemanticOptions& o);
void Bind(FieldBinder& b, OctoMapMapperOptions& o);
void Bind(FieldBinder& b, VoxelMapperOptions& o);
#ifdef REEFMAP_HAVE_OPEN3D
void Bind(FieldBinder& b, Open3DTsdfMapperOptions& o);
#endif

}  // namespace reefmap
