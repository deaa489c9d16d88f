# Stereolabs ZED2 left camera at VGA (672x376), the camera on the thesis' uDrone.
source: "Stereolabs ZED2 datasheet (HFOV 110 deg at 2.12 mm); typical VGA factory calibration"
camera: {fx: 264.0, fy: 264.0, cx: 336.0, cy: 188.0, width: 672, height: 376}
depth_scale: 1000
