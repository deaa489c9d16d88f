# Intel RealSense D435 (active infrared stereo), depth noise for reefmap's DepthNoiseOptions.
sensor: Intel RealSense D435
model: stereo
# Baseline 50 mm: Intel RealSense D400 series product family datasheet (rev. 014), Table 4-5.
baseline_m: 0.050
# Sub-pixel RMS error about 0.08 px in good conditions: Intel, "Tuning depth cameras for best
# performance" (white paper, Grunnet-Jepsen et al. 2019), section on subpixel RMS.
disparity_sigma_px: 0.08
# The D4 ASIC reports disparity with 5 fractional bits (1/32 px): same white paper.
subpixel_levels: 32
# Minimum depth ~0.28 m at 1280x720 (datasheet "Min-Z"); ideal range up to ~10 m (datasheet).
min_depth_m: 0.28
max_depth_m: 10.0
# Not published; stereo matching degrades at grazing angles. Assumed value.
max_incidence_deg: 80.0
