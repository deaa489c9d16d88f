# Which association gate and local map the surfel mapper's defaults should be: the normal gate
# (fusion.max_normal_angle_deg: the thesis asks only for a "similar" normal) at 30, 45, 60 and
# 89 degrees, each with the local map of the pose graph alone (local_map_radius_m: 0, the
# thesis) and with every keyframe within 4 m, on the comparison's room and reef survey (CNN-like
# labels) without depth noise, with Kinect and with ZED 2 stereo noise, three seeds (144 runs,
# 59 CPU-minutes on one thread per run). Every method spells both values out, so the table
# does not move when the defaults do. Poses are ground truth here; drift.yaml measures the same
# options on drifting odometry (set them in its surfel_options block). The README's "Choosing
# the surfel defaults" section says what was chosen and why.
#   bash scripts/run_shards.sh ./build/reefmap experiments/configs/ablation_fusion.yaml runs 2 logs/ablation_fusion
#   ./build/reefmap table runs/ablation_fusion --config experiments/configs/ablation_fusion.yaml
experiment: ablation_fusion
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
methods:
  - name: surfel
    mapper: surfel
    semantics: {model: multiclass_logodds}
    sweep:
      options.fusion.max_normal_angle_deg: [30, 45, 60, 89]
      options.local_map_radius_m: [0, 4]
seeds: [1, 2, 3]
metrics: [geometry, semantics, class_area, runtime]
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
