# Stereolabs ZED 2 (passive stereo), depth noise for reefmap's DepthNoiseOptions.
sensor: Stereolabs ZED 2
model: stereo
# Baseline 120 mm and depth range 0.3-20 m: Stereolabs ZED 2 datasheet (2020).
baseline_m: 0.12
min_depth_m: 0.3
max_depth_m: 20.0
# Stereolabs publishes no sub-pixel error; 0.2 px is an assumed value typical of passive
# semi-global matching on textured scenes (Hirschmueller, PAMI 2008 reports 0.1-0.3 px).
disparity_sigma_px: 0.2
# Assumed 1/16 px disparity resolution (common SGM fixed-point output, e.g. OpenCV StereoSGBM).
subpixel_levels: 16
# Assumed: passive stereo fails on strongly slanted surfaces.
max_incidence_deg: 75.0
