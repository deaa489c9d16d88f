# Bishop-like fault scarp (~20 m climb) for multirotor terrain following: a straight flight
# across the scarp in air, the camera pitched forward and down. Depth beyond 13 m needs a scale
# below 5000, hence depth_scale 1000 (1 mm steps, up to 65 m).
scene: fault_scarp
scene_options: {size_x_m: 80.0, size_y_m: 40.0, climb_m: 20.0, scarp_width_m: 10.0}
seed: 1
camera: {fx: 320.0, fy: 320.0, cx: 319.5, cy: 239.5, width: 640, height: 480}
trajectory:
  type: line
  frames: 200       # 0.37 m apart along the 73 m flight
  rate_hz: 10
  start_m: [-35.0, 0.0, 8.0]
  end_m: [35.0, 0.0, 30.0]
  pitch_down_deg: 50.0
render:
  light_direction_W: [0.5, 0.3, -1.0]
  background_rgb: [0.55, 0.7, 0.9]
depth_noise:
  preset: zed2_stereo
depth_scale: 1000
