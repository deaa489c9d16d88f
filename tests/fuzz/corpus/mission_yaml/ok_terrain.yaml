# Thesis chapter 2: a multirotor keeps 5 m above the Bishop-like fault scarp (a ~20 m climb),
# tracking a constant 2 m/s forward reference with nonlinear MPC (eq. 2.1, N = 20 steps of
# 0.1 s). Its depth camera, pitched 30 degrees forward of nadir, feeds the elevation map whose
# height ahead sets the reference altitude.
mission: terrain_following
seed: 1
scene: fault_scarp
scene_options: {size_x_m: 90.0, size_y_m: 30.0, climb_m: 20.0, scarp_width_m: 10.0}
rig:
  downward_camera: {fx: 160.0, fy: 160.0, cx: 79.5, cy: 59.5, width: 160, height: 120}
  downward_tilt_forward_deg: 30.0
sensors:
  downward_stride_px: 4
  max_range_m: 30.0
  depth_noise: {model: stereo}
options:
  duration_s: 36.0
  control_period_s: 0.1
  start_W: [-38.0, 0.0, 5.0]
  reference: {forward_speed_mps: 2.0, clearance_m: 5.0}
sequence:
  rate_hz: 5
  camera: {fx: 320.0, fy: 320.0, cx: 319.5, cy: 239.5, width: 640, height: 480}
  render: {light_direction_W: [0.5, 0.3, -1.0], background_rgb: [0.55, 0.7, 0.9]}
  depth_noise: {preset: zed2_stereo}
  depth_scale: 1000
