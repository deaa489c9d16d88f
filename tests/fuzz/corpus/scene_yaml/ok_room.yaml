scene: indoor_room
seed: 1
camera: {fx: 66, fy: 66, cx: 39.5, cy: 29.5, width: 80, height: 60}
trajectory: {type: orbit, frames: 4, rate_hz: 10, centre_m: [0, 0, 0.3], radius_m: 1.5, height_above_m: 1.0, revolutions: 0.2}
depth_noise: {preset: kinect_v1}
segmentation_noise: {blobs_per_frame: 2}
