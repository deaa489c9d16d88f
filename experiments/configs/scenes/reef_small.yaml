# Small coral reef patch for CI and the quickstart: a lawnmower survey over 12 m x 12 m of reef
# with a drop-off, sand, rock and the three coral classes, in water. 40 frames at 320x240.
scene: coral_reef
scene_options:
  size_x_m: 12.0
  size_y_m: 12.0
  cell_m: 0.125
  relief_wavelength_m: 8.0
  drop_height_m: 2.0
  drop_meander_m: 2.0
  branching_colonies: 14
  mound_colonies: 14
  table_colonies: 4
seed: 1
camera: {fx: 262.5, fy: 262.5, cx: 159.5, cy: 119.5, width: 320, height: 240}
trajectory:
  type: lawnmower
  frames: 40
  rate_hz: 5
  x_min_m: -4.0
  x_max_m: 4.0
  y_min_m: -4.0
  y_max_m: 4.0
  line_spacing_m: 2.0
  altitude_z_m: 4.0
render:
  underwater: true
  light_direction_W: [0.2, 0.1, -1.0]
depth_noise:
  preset: kinect_v1
  max_depth_m: 6.0      # a survey camera sees the whole patch from its altitude
segmentation_noise:
  blobs_per_frame: 1
  blob_min_radius_px: 4
  blob_max_radius_px: 12
depth_scale: 5000
