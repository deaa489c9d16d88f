# The README's main job: the semantic surfel mapper against the OctoMap and voxel-TSDF
# baselines on a small room and a small reef patch (40 frames each at 320x240), with Kinect
# depth noise and noisy segmentation labels. Runs in about a minute on 2 cores:
#   ./build/reefmap run experiments/configs/quickstart.yaml
experiment: quickstart
definitions:
  semantics: &semantics {model: multiclass_logodds}
datasets:
  - {name: room, generate: scenes/room_small.yaml}
  - {name: reef, generate: scenes/reef_small.yaml}
methods:
  - name: surfel
    mapper: surfel
    semantics: *semantics
  - name: octomap_5cm
    mapper: octomap
    options: {resolution_m: 0.05, max_range_m: 6.0}
    semantics: *semantics
  - name: voxel_5cm
    mapper: voxel
    options: {voxel_size_m: 0.05, truncation_distance_m: 0.15, max_depth_m: 6.0}
    semantics: *semantics
seeds: [1]
metrics: [geometry, semantics, class_area, runtime, memory, trajectory]
