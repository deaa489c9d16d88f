# TUM RGB-D benchmark, freiburg2 Kinect.
source: "Sturm et al., IROS 2012; TUM RGB-D 'file formats' page, calibrated intrinsics"
camera: {fx: 520.9, fy: 521.0, cx: 325.1, cy: 249.7, width: 640, height: 480}
depth_scale: 5000
distortion: [0.2312, -0.7849, -0.0033, -0.0001, 0.9172]
notes: "reefmap's pinhole model ignores the distortion; undistort the images first for best accuracy"
