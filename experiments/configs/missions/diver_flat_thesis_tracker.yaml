# The flat-seabed mission with the Kalman filter exactly as published (P0 = 0, Q = 1e-13·I,
# R = I): the gain stays ≈ 0, the track freezes at the first detection and the robot parks there
# while the diver swims away. Compare its metrics with diver_flat.yaml (the tuned default).
mission: diver_following
seed: 1
scene: flat_seabed
scene_options: {size_x_m: 60.0, size_y_m: 30.0, cell_m: 0.5}
tracker_preset: thesis
sensors:
  downward_stride_px: 4
  depth_noise: {model: stereo}
  render: {underwater: true}
options:
  duration_s: 120.0
  dt_s: 0.05
  robot_start_W: [-20.0, 0.0, 3.0]
  diver: {kind: sinusoid, amplitude_m: 5.0, angular_frequency_radpm: 0.2, start_xy_m: [-15.0, 0.0],
          speed_mps: 0.25, height_above_terrain_m: 1.75}
  detector: {box_noise_sigma_px: 1.0, miss_probability: 0.05, surface_to_centre_m: 0.6}
