# The full comparison: the semantic surfel mapper against its pixel-surfel ablation (one surfel
# per 4- or 8-px block), semantic OctoMap and the voxel TSDF on the
# room, the coral reef and the sinusoidal seabed, at three depth-noise levels, three resolutions
# for the baselines (OctoMap at 2 cm on the room only, see below), every fusion model for the
# surfels, three seeds: 360 runs, about 7 CPU-hours on one thread per run (the room's OctoMap 2 cm
# runs take 5-14 min each, 1.0-1.5 s per 640x480 frame; the surfel runs 20-40 s with their
# scoring). Runs go seed by seed, so a stopped
# sweep tables every row over the seeds it finished. Run one shard per core,
# each one run at a time, so that every run's peak RSS is its own (runs sharing a process with
# --jobs 2 record it as not measured), and merge with `reefmap table`; a stopped shard resumes:
#   bash scripts/run_shards.sh ./build/reefmap experiments/configs/comparison.yaml runs 2 logs/comparison
#   ./build/reefmap table runs/comparison --config experiments/configs/comparison.yaml
# The room and the reef get CNN-like label noise (segmentation_noise preset cnn_like: similar
# classes confused in persisting patches, wandering boundaries, drifting false blobs; per-frame
# mIoU about 0.7), so that fusing many views has errors to correct: the "fusion gain" column is
# the mIoU of the map's labels rendered into the input frames minus that of the input labels,
# on the same pixels (metrics.json /fusion).
experiment: comparison
definitions:
  noise_levels: &noise_levels {depth_noise.preset: [none, kinect_v1, zed2_stereo]}
  cnn_labels: &cnn_labels {segmentation_noise: {preset: cnn_like}}
datasets:
  - name: room
    generate: scenes/indoor_room.yaml
    overrides: *cnn_labels
    sweep: *noise_levels
  - name: reef
    generate: scenes/coral_reef.yaml
    overrides: *cnn_labels
    sweep: *noise_levels
  - name: sinusoid
    generate: scenes/sinusoidal_seabed.yaml
    sweep: *noise_levels
methods:
  - name: surfel
    mapper: surfel
    sweep: {semantics.model: [binary_logodds, multiclass_logodds, bayesian, majority]}
  - name: surfel_thesis
    mapper: surfel
    semantics: {model: binary_logodds, ism_log_odds: thesis_printed}
  # The local map of the graph alone (the default) misses a survey's neighbouring lane, many hops
  # back; keyframes within 4 m bring it in (on exact poses: with drift it costs completeness,
  # README "Drift and loop closure").
  - name: surfel_nearby
    mapper: surfel
    options: {local_map_radius_m: 4.0}
    semantics: {model: multiclass_logodds}
  - name: pixel_surfel  # the ablation: one surfel per pixel block instead of per superpixel
    mapper: pixel_surfel
    semantics: {model: multiclass_logodds}  # the model of the baselines and of one surfel row
    sweep: {options.pixel_stride: [4, 8]}
  - name: octomap
    mapper: octomap
    options: {max_range_m: 8.0}
    semantics: {model: multiclass_logodds}
    sweep: {options.resolution_m: [0.05, 0.1]}
  # OctoMap at 2 cm on the room only: on the 40 x 40 m reef and the seabed one run takes more than
  # 50 min of CPU and 1.2-1.7 GB (18 runs, about 15 CPU-hours more); drop `datasets:` to run them.
  - name: octomap
    mapper: octomap
    options: {max_range_m: 8.0}
    semantics: {model: multiclass_logodds}
    sweep: {options.resolution_m: [0.02]}
    datasets: [room]
  - name: voxel
    mapper: voxel
    options: {max_depth_m: 8.0}
    semantics: {model: multiclass_logodds}
    sweep:
      options.voxel_size_m: [0.02, 0.05, 0.1]
seeds: [1, 2, 3]
metrics: [geometry, semantics, class_area, runtime, memory, trajectory]
# Every run maps from ground-truth poses, so the trajectory columns would read 0 in every row
# (they stay in metrics.json); frame CPU time, not the wall-clock frame time, because shards
# share the machine.
table:
  metrics:
    - accuracy
    - precision@2cm
    - completeness@2cm
    - F@2cm
    - mIoU
    - fusion gain
    - class area error
    - frame CPU time
    - map
    - peak RSS
