# Quickstart room (thesis Fig. 4.3-like): floor, walls, table, shelf and blue objects among
# others, seen by a Kinect-like camera orbiting the middle of the room. 40 frames at 320x240
# generate in a few seconds:
#   reefmap generate experiments/configs/scenes/room_small.yaml --out runs/quickstart/room --overwrite
scene: indoor_room
scene_options:
  size_x_m: 6.0
  size_y_m: 5.0
  wall_height_m: 2.5
  blue_objects: 4
  other_objects: 5
seed: 1
camera: {fx: 262.5, fy: 262.5, cx: 159.5, cy: 119.5, width: 320, height: 240}  # Kinect at half resolution
trajectory:
  type: orbit
  frames: 40
  rate_hz: 10
  centre_m: [0.0, 0.0, 0.3]
  radius_m: 1.8
  height_above_m: 1.2
  revolutions: 1.0
render:                # a lit room: daylight, a ceiling lamp, glossy objects (rgb only)
  light_direction_W: [0.3, 0.2, -1.0]
  light_intensity: 0.35          # daylight from the windows
  ambient: 0.2                   # light bounced off walls and ceiling
  point_light_intensity: 0.8     # ceiling lamp over the room's middle, inverse-square fall-off
  point_light_W: [0.0, 0.0, 2.4]
  point_light_reference_m: 2.0
  specular_weight: 0.35          # plastic and painted surfaces: white highlights
  specular_exponent: 40
  smooth_shading_crease_deg: 40  # round objects shade round, box edges stay sharp
# camera_noise: the default consumer RGB-D colour camera (shot and read noise, Bayer, vignetting)
depth_noise:
  preset: kinect_v1
  max_depth_m: 6.0      # the room's far walls stay in range
segmentation_noise:
  boundary_shift_class_ids: [13]   # blue_object grows by 2 px, as an over-eager detector
  boundary_shift_px: [2]
  blobs_per_frame: 1
  blob_min_radius_px: 4
  blob_max_radius_px: 10
depth_scale: 5000
