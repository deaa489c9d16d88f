# Microsoft Kinect v1 (structured light), depth noise for reefmap's DepthNoiseOptions.
sensor: Microsoft Kinect v1
model: kinect
# Axial and lateral noise: Nguyen, Izadi & Lovell, "Modeling Kinect Sensor Noise for Improved
# 3D Reconstruction and Tracking", 3DIMPVT 2012, eqs. for sigma_z(z, theta) and sigma_L(theta).
axial_base_m: 0.0012
axial_quadratic_m: 0.0019
axial_offset_m: 0.4
axial_angle_m: 0.0001
lateral_base_px: 0.8
lateral_angle_px: 0.035
# Nguyen et al. measured 0.5-3 m; Microsoft specifies 0.8-4.0 m in default mode. We keep 0.5 m.
min_depth_m: 0.5
max_depth_m: 4.0
# Nguyen et al. fitted angles up to about 70 degrees; beyond that the sensor returns holes.
max_incidence_deg: 70.0
# Projector-camera baseline 7.5 cm (Khoshelham & Elberink, Sensors 2012) and 1/8 px disparity
# steps (Konolige & Mihelich, "Technical description of Kinect calibration", ROS wiki 2011);
# used only by the stereo-type models.
baseline_m: 0.075
subpixel_levels: 8
