# What the pose graph buys: the quickstart room and reef mapped from drifting odometry instead
# of ground-truth poses. Each camera circles its scene twice, so the second lap revisits the
# first and the place recogniser closes loops. The surfel mapper runs with loop closure
# (pose-graph optimisation + deformation of the map) and without; the voxel TSDF and OctoMap
# map from the same drifted poses (every mapper of a dataset gets the same odometry).
#   ./build/reefmap run experiments/configs/drift.yaml
#
# Odometry drift (datasets/noise/pose_drift.h): a random walk of 5 mm/√m per axis in position
# and 0.005 rad/√m (0.29°/√m) in heading; roll and pitch stay exact, as a gravity-aligned
# visual-inertial odometry keeps them. Heading dominates, as it does in such an odometry, where
# yaw is the direction gravity does not observe. Over the room's 22.3 m (seeds 1–3) the odometry
# ends 5–12 cm and 0.5–2.8° off, over the reef's 37.4 m 11–19 cm and 0.6–2.9°: 0.2–0.5 % of the
# distance travelled, what a good visual-inertial odometry achieves.
#
# Loop closure is a ground-truth oracle (core/posegraph/ground_truth_loop_detector.h): a revisit
# is a keyframe whose true pose is within 0.5 m and 30° of an older one outside the local map.
# This config makes it miss 30 % of them and measure the relative pose with 1 cm / 0.5° (σ per
# axis) of noise, as an appearance-based detector with frame-to-frame registration would, and
# tells the optimiser those σ. The sequential edges' σ are the drift model's
# (odometry_*_per_sqrt_m: σ² = σ_fixed² + σ_walk²·Δs, Δs the distance between keyframes), so
# neither the drift nor the graph's weights are left at a default that decides the result.
experiment: drift
definitions:
  semantics: &semantics {model: multiclass_logodds}
  drift: &drift
    pose_drift: {translation_sigma_m_per_sqrt_m: 0.005, yaw_sigma_rad_per_sqrt_m: 0.005}
  surfel_options: &surfel_options   # the sequential edges' σ: the drift model above
    odometry_translation_sigma_m: 0.001
    odometry_translation_sigma_m_per_sqrt_m: 0.005
    odometry_rotation_sigma_deg: 0.01
    odometry_rotation_sigma_deg_per_sqrt_m: 0.29   # 0.005 rad
  loops: &loops
    enabled: true
    miss_rate: 0.3
    translation_noise_m: 0.01
    rotation_noise_deg: 0.5
    translation_sigma_m: 0.01
    rotation_sigma_deg: 0.5
datasets:
  - name: room
    generate: scenes/room_small.yaml
    pose_source: odometry
    overrides:
      <<: *drift
      trajectory.revolutions: 2.0
      trajectory.frames: 80
  - name: reef
    generate: scenes/reef_small.yaml
    pose_source: odometry
    overrides:
      <<: *drift
      trajectory:   # an ROV circling a reef site twice, looking in and down at about 50°
        type: orbit
        frames: 120
        rate_hz: 10
        centre_m: [0.0, 0.0, 0.0]
        radius_m: 3.0
        height_above_m: 3.5
        revolutions: 2.0
methods:
  - name: surfel_loops
    mapper: surfel
    options: {<<: *surfel_options, loop_closure: *loops}
    semantics: *semantics
  - name: surfel_odometry
    mapper: surfel
    options: {<<: *surfel_options, loop_closure: {<<: *loops, enabled: false}}
    semantics: *semantics
  - name: voxel_5cm
    mapper: voxel
    options: {voxel_size_m: 0.05, truncation_distance_m: 0.15, max_depth_m: 6.0}
    semantics: *semantics
  - name: octomap_5cm
    mapper: octomap
    options: {resolution_m: 0.05, max_range_m: 6.0}
    semantics: *semantics
seeds: [1, 2, 3]
metrics: [geometry, semantics, class_area, runtime, memory, trajectory]
table:
  metrics:
    - input ATE      # the odometry every mapper of the dataset was given
    - keyframe ATE   # the surfel mapper's keyframes after optimisation (none for voxel/OctoMap)
    - accuracy
    - precision@2cm
    - completeness@2cm
    - F@2cm
    - mIoU
