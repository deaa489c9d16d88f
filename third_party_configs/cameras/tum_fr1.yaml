# TUM RGB-D benchmark, freiburg1 Kinect (colour camera; depth is registered to it).
source: "Sturm et al., IROS 2012; TUM RGB-D 'file formats' page, calibrated intrinsics"
camera: {fx: 517.3, fy: 516.5, cx: 318.6, cy: 255.3, width: 640, height: 480}
depth_scale: 5000
distortion: [0.2624, -0.9531, -0.0054, 0.0026, 1.1633]
notes: "reefmap's pinhole model ignores the distortion; undistort the images first for best accuracy"
