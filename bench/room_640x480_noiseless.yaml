# The room sequence the surfel pipeline's frame time is quoted on (bench/README.md): the thesis'
# indoor room at full Kinect resolution, 90 frames (3 s at 30 Hz) of the loop around it, without
# depth, label or pose noise, so that speed is compared on the same map every time:
#   reefmap generate bench/room_640x480_noiseless.yaml --out runs/bench/room90 --overwrite
#   reefmap map runs/bench/room90 --method surfel --threads 1 --out runs/bench/room90_surfel
scene: indoor_room
scene_options: {size_x_m: 8.0, size_y_m: 6.0, wall_height_m: 3.0, blue_objects: 4, other_objects: 6}
seed: 1
camera: {fx: 525.0, fy: 525.0, cx: 319.5, cy: 239.5, width: 640, height: 480}
trajectory:
  type: loop
  frames: 90
  rate_hz: 30
  centre_m: [0.0, 0.0, 1.6]
  radius_m: 1.5
  pitch_down_deg: 35.0
