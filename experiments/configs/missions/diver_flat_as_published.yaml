# diver_flat.yaml with every thesis preset of chapter 3 at once — the published algorithm, where
# reefmap's defaults depart from it (see the README's "departs from the thesis" section): the
# Kalman filter of §3.5.2, eq. 3.1 on all centre-line pixels, eq. 3.6's thrust sign and eq. 3.7's
# fixed roll reference. Compare its metrics.json with diver_flat.yaml's (paper/ does, in one table).
#   ./build/reefmap simulate experiments/configs/missions/diver_flat_as_published.yaml --out sim/diver_flat_as_published
mission: diver_following
seed: 1
tracker_preset: thesis          # §3.5.2: P0 = 0, Q = 1e-13·I, R = I
scene: flat_seabed
scene_options: {size_x_m: 60.0, size_y_m: 30.0, cell_m: 0.5}
sensors:
  downward_stride_px: 4
  depth_noise: {model: stereo}
  render: {underwater: true}
options:
  duration_s: 120.0
  dt_s: 0.05
  robot_start_W: [-20.0, 0.0, 3.0]
  diver: {kind: sinusoid, amplitude_m: 5.0, angular_frequency_radpm: 0.2, start_xy_m: [-15.0, 0.0],
          speed_mps: 0.25, height_above_terrain_m: 1.75}
  # Eq. 3.1 as printed: the mean depth of every pixel on the box's centre lines, the diver's
  # visible surface taken as its position (no surface-to-centre offset).
  detector: {box_noise_sigma_px: 1.0, miss_probability: 0.05, surface_to_centre_m: 0.0,
             centre_line_pixels: all}
  # Eq. 3.6's thrust sign from the full force, eq. 3.7 with the fixed roll reference.
  controller: {thrust_sign: equation_3_6, heading_aligned_roll_reference: false}
