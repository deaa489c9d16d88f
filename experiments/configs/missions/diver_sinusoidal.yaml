# Thesis §3.6, experiment (ii): the sinusoidal seabed (1 m amplitude, 10 m wavelength) with the
# diver on y = 2·sin(0.2x) (Figs. 3.10 and 3.11). Pitching to change depth moves the forward
# camera, so the diver leaves the view at times and the tracker predicts through the gaps.
mission: diver_following
seed: 1
scene: sinusoidal_seabed
scene_options: {size_x_m: 60.0, size_y_m: 30.0, amplitude_m: 1.0, wavelength_m: 10.0, cell_m: 0.2}
sensors:
  downward_stride_px: 4
  depth_noise: {model: stereo}
  render: {underwater: true}
options:
  duration_s: 120.0
  dt_s: 0.05
  robot_start_W: [-20.0, 0.0, 3.0]
  diver: {kind: sinusoid, amplitude_m: 2.0, angular_frequency_radpm: 0.2, start_xy_m: [-15.0, 0.0],
          speed_mps: 0.25, height_above_terrain_m: 1.75}
  detector: {box_noise_sigma_px: 1.0, miss_probability: 0.05, surface_to_centre_m: 0.6}
