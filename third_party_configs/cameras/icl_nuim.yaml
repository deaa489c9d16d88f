# ICL-NUIM (Handa et al., ICRA 2014). fy is negative: the camera frame has y pointing up.
source: "Handa et al., ICRA 2014; ICL-NUIM dataset page, calibration matrix"
camera: {fx: 481.20, fy: -480.0, cx: 319.5, cy: 239.5, width: 640, height: 480}
depth_scale: 5000
