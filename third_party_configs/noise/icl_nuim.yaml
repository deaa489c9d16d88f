# ICL-NUIM synthetic Kinect noise (Handa, Whelan, McDonald & Davison, ICRA 2014, section III-C).
sensor: ICL-NUIM simulated Kinect
model: icl_nuim
# Pixel offsets drawn from N(0, 0.5^2) px and bilinear resampling (Handa et al. 2014).
jitter_sigma_px: 0.5
# Disparity noise N(0, (1/6)^2) px and quantisation to 1/8 px, after Barron & Malik (2013) as
# used by Handa et al. 2014; Kinect baseline 7.5 cm.
disparity_sigma_px: 0.1666667
subpixel_levels: 8
baseline_m: 0.075
min_depth_m: 0.4
max_depth_m: 8.0
max_incidence_deg: 80.0
