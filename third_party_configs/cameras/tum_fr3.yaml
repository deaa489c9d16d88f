# TUM RGB-D benchmark, freiburg3 Asus Xtion (images are already undistorted).
source: "Sturm et al., IROS 2012; TUM RGB-D 'file formats' page"
camera: {fx: 535.4, fy: 539.2, cx: 320.1, cy: 247.6, width: 640, height: 480}
depth_scale: 5000
distortion: [0, 0, 0, 0, 0]
