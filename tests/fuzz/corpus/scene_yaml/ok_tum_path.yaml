scene: flat_seabed
camera: {fx: 20, fy: 20, cx: 7.5, cy: 5.5, width: 16, height: 12}
trajectory: {type: tum_file, file: poses.txt}
