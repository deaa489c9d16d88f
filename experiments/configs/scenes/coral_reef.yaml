# The full procedural reef (40 m x 40 m, ~205k seabed triangles plus colonies), surveyed by a
# lawnmower at 640x480 with Kinect-like depth noise, imperfect segmentation and odometry drift.
scene: coral_reef
scene_options: {size_x_m: 40.0, size_y_m: 40.0, cell_m: 0.125}
seed: 1
camera: {fx: 525.0, fy: 525.0, cx: 319.5, cy: 239.5, width: 640, height: 480}
trajectory:
  type: lawnmower
  frames: 400       # 0.5 m apart along the 200 m survey
  rate_hz: 10
  x_min_m: -10.0
  x_max_m: 10.0
  y_min_m: -10.0
  y_max_m: 10.0
  line_spacing_m: 2.5
  altitude_z_m: 6.0
render: {underwater: true}
depth_noise:
  preset: kinect_v1
  max_depth_m: 8.0
segmentation_noise:
  boundary_shift_class_ids: [2]   # branching corals are under-segmented by 1 px
  boundary_shift_px: [-1]
  blobs_per_frame: 2
  blob_min_radius_px: 5
  blob_max_radius_px: 20
pose_drift: {translation_sigma_m_per_sqrt_m: 0.01, yaw_sigma_rad_per_sqrt_m: 0.002}
