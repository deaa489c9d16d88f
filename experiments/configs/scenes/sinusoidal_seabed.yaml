# Thesis terrain (ii): a sinusoidal sand seabed (1 m amplitude, 10 m wavelength), a straight
# transect pitched 45 degrees down.
scene: sinusoidal_seabed
scene_options: {amplitude_m: 1.0, wavelength_m: 10.0, cell_m: 0.2}
seed: 1
camera_preset: realsense_d435
trajectory:
  type: line
  frames: 300       # 0.1 m apart along the 30 m transect
  rate_hz: 10
  start_m: [-15.0, 0.0, 3.5]
  end_m: [15.0, 0.0, 3.5]
  pitch_down_deg: 45.0
render: {underwater: true}
depth_noise: {preset: realsense_d435}
