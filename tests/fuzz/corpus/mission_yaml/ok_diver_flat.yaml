# Thesis §3.6, experiment (i): diver following over a flat seabed (Figs. 3.8 and 3.9). The diver
# swims y = 5·sin(0.2x) at 0.25 m/s, 1.75 m above the sand; the AUV starts 3 m above the seabed
# and keeps 1.75 m above the terrain while following 2.5 m behind the diver.
mission: diver_following
seed: 1
scene: flat_seabed
scene_options: {size_x_m: 60.0, size_y_m: 30.0, cell_m: 0.5}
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
