# The sweep the cluster tests shard four ways (Slurm job array, GNU parallel): two small
# datasets × two methods × two seeds = 8 runs of a few seconds each, with the quality columns
# only, so the merged table of the shards must equal the unsharded run's byte for byte.
experiment: sweep_small
definitions:
  small: &small {camera: {fx: 131.25, fy: 131.25, cx: 79.5, cy: 59.5, width: 160, height: 120},
                 trajectory.frames: 10}
datasets:
  - {name: room, generate: scenes/room_small.yaml, overrides: *small}
  - {name: reef, generate: scenes/reef_small.yaml, overrides: *small}
methods:
  - {name: surfel, mapper: surfel, options: {superpixels: {grid_size_px: 6}},
     semantics: {model: multiclass_logodds}}
  - {name: voxel_5cm, mapper: voxel, options: {voxel_size_m: 0.05, truncation_distance_m: 0.15},
     semantics: {model: multiclass_logodds}}
seeds: [1, 2]
metrics: [geometry, semantics, runtime]
evaluation:
  geometry: {sampling: {density_per_m2: 5000}}
table:
  metrics: [accuracy, completeness@2cm, F@2cm, mIoU]
