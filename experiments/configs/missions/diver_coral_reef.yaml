# Thesis §3.6, experiment (iii): diver following over the procedural coral reef (Figs. 3.12 and
# 3.13): corals count as terrain, so the AUV rides over colonies and the drop-off. The downward
# camera is also rendered along the flown path into a reefmap sequence (sequence/), so the
# semantic mapper can map the reef the robot surveyed:
#   reefmap simulate experiments/configs/missions/diver_coral_reef.yaml --out sim/reef
#   reefmap map sim/reef/sequence --out sim/reef_map
mission: diver_following
seed: 1
scene: coral_reef
scene_options: {size_x_m: 40.0, size_y_m: 30.0, cell_m: 0.125}
sensors:
  downward_stride_px: 4
  depth_noise: {model: stereo}
  render: {underwater: true}
options:
  duration_s: 120.0
  dt_s: 0.05
  robot_start_W: [-19.0, 0.0, 6.5]
  diver: {kind: sinusoid, amplitude_m: 2.0, angular_frequency_radpm: 0.2, start_xy_m: [-14.0, 0.0],
          speed_mps: 0.25, height_above_terrain_m: 1.75}
  detector: {box_noise_sigma_px: 1.0, miss_probability: 0.05, surface_to_centre_m: 0.6}
sequence:
  rate_hz: 5
  camera: {fx: 262.5, fy: 262.5, cx: 159.5, cy: 119.5, width: 320, height: 240}
  render: {underwater: true}
  depth_noise: {preset: kinect_v1, max_depth_m: 6.0}
  segmentation_noise: {blobs_per_frame: 1, blob_min_radius_px: 4, blob_max_radius_px: 12}
