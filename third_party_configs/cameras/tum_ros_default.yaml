# ROS default Kinect intrinsics, used by TUM for sequences whose sensor is unknown.
source: "TUM RGB-D 'file formats' page (ROS default parameters)"
camera: {fx: 525.0, fy: 525.0, cx: 319.5, cy: 239.5, width: 640, height: 480}
depth_scale: 5000
