# A scuba diver swimming across a flat seabed under a hovering camera (dynamic object, class
# diver; the diver is rendered but is not part of scene.ply, which holds the static seabed).
scene: flat_seabed
scene_options: {size_x_m: 20.0, size_y_m: 20.0, cell_m: 0.25}
seed: 1
camera: {fx: 262.5, fy: 262.5, cx: 159.5, cy: 119.5, width: 320, height: 240}
trajectory:
  type: orbit
  frames: 60
  rate_hz: 10
  centre_m: [0.0, 0.0, 0.0]
  radius_m: 3.0
  height_above_m: 3.0
  revolutions: 0.5
render: {underwater: true}
depth_noise: {preset: kinect_v1, max_depth_m: 6.0}
diver:
  start_m: [-1.5, 0.0, 1.0]     # hips 1 m above the seabed
  velocity_mps: [0.5, 0.0, 0.0] # swims along +x at 0.5 m/s
  yaw_deg: 0.0                  # head towards +x
  height_m: 1.8
