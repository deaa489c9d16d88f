# The thesis' indoor test room (Fig. 4.3) at full size, a 640x480 Kinect looping around it with
# drifting odometry (the loop returns to its start, for loop closure).
scene: indoor_room
scene_options: {size_x_m: 8.0, size_y_m: 6.0, wall_height_m: 3.0, blue_objects: 4, other_objects: 6}
seed: 1
camera: {fx: 525.0, fy: 525.0, cx: 319.5, cy: 239.5, width: 640, height: 480}
trajectory:
  type: loop
  frames: 300       # 10 s at 30 Hz around the 9.4 m loop
  rate_hz: 30
  centre_m: [0.0, 0.0, 1.6]
  radius_m: 1.5
  pitch_down_deg: 35.0
render:                # lit like the quickstart room: daylight, a ceiling lamp, glossy objects
  light_intensity: 0.35
  ambient: 0.2
  point_light_intensity: 0.8
  point_light_W: [0.0, 0.0, 2.9]
  point_light_reference_m: 2.5
  specular_weight: 0.35
  specular_exponent: 40
  smooth_shading_crease_deg: 40
depth_noise: {preset: kinect_v1}
segmentation_noise:
  boundary_shift_class_ids: [13]
  boundary_shift_px: [2]
  blobs_per_frame: 1
pose_drift: {translation_sigma_m_per_sqrt_m: 0.005, yaw_sigma_rad_per_sqrt_m: 0.002}
