# Intel RealSense D435 depth stream at 640x480 (typical factory calibration; calibrate yours).
source: "Intel RealSense D400 series datasheet (HFOV 87 deg at 1280x720), scaled to 640x480"
camera: {fx: 383.0, fy: 383.0, cx: 320.0, cy: 240.0, width: 640, height: 480}
depth_scale: 1000
