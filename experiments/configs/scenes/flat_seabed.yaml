# Thesis terrain (i): a flat sand seabed surveyed by a lawnmower pattern, in water.
scene: flat_seabed
scene_options: {size_x_m: 40.0, size_y_m: 40.0, depth_z_m: 0.0, cell_m: 0.5}
seed: 1
camera_preset: realsense_d435
trajectory:
  type: lawnmower
  frames: 300       # 0.67 m apart along the 200 m survey
  rate_hz: 10
  x_min_m: -10.0
  x_max_m: 10.0
  y_min_m: -10.0
  y_max_m: 10.0
  line_spacing_m: 2.5
  altitude_z_m: 3.0
render: {underwater: true}
depth_noise: {preset: realsense_d435}
pose_drift: {translation_sigma_m_per_sqrt_m: 0.01, yaw_sigma_rad_per_sqrt_m: 0.002}
