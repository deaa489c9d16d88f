# The coral-reef diver mission (diver_coral_reef.yaml) recorded through the forward camera the
# AUV follows the diver with: an RGB-D sequence with ground truth in which the diver (class
# "diver") swims through the reef along its recorded path, seen where the mission's detector saw
# it. A moving, labelled object for the mappers (they have no dynamic-object handling, so the
# diver leaves a trail of surfels: a test case for such work).
#   reefmap simulate experiments/configs/missions/diver_coral_reef_forward.yaml --out sim/reef_fwd
#   reefmap map sim/reef_fwd/sequence --out sim/reef_fwd_map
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
  view: forward          # intrinsics: the rig's forward camera
  render: {underwater: true}
  depth_noise: {preset: kinect_v1, max_depth_m: 10.0}
  segmentation_noise: {blobs_per_frame: 1, blob_min_radius_px: 4, blob_max_radius_px: 12}
