# Which surfel pruning rule and plane-fit threshold the surfel mapper's defaults should be:
# three pruning rules, the two that keep rarely-seen surface at two superpixel inlier ratios
# (Wang et al.'s rule at the former ratio only), on the quickstart room and reef at two frame
# densities (20 and 40 frames along the same path) and two depth-noise levels, three seeds
# (120 runs). Speed is not compared here (the benchmarks and the comparison do). Every method
# spells its swept values out, so the table does not move when the defaults do. The README's "Choosing the surfel defaults" section shows the table and the choice.
#   ./build/reefmap run experiments/configs/ablation_surfel.yaml
experiment: ablation_surfel
definitions:
  axes: &axes {trajectory.frames: [40, 20], depth_noise.preset: [kinect_v1, none]}
  semantics: &semantics {model: multiclass_logodds}
  inlier_ratios: &inlier_ratios {options.superpixels.min_inlier_ratio: [0.8, 0.5]}
datasets:
  - {name: reef, generate: scenes/reef_small.yaml, sweep: *axes}
  - {name: room, generate: scenes/room_small.yaml, sweep: *axes}
methods:
  # Wang et al. 2019: fewer than 3 observations within 5 keyframes of creation → removed.
  - name: rarely_seen_3in5
    mapper: surfel
    options: {pruning: {rule: rarely_seen, min_observations: 3, window_keyframes: 5}}
    semantics: *semantics
    sweep: {options.superpixels.min_inlier_ratio: [0.8]}
  # No count-based pruning: only the fusion's free-space removal (the camera saw through it).
  - name: free_space_only
    mapper: surfel
    options: {pruning: {rule: rarely_seen, min_observations: 1, window_keyframes: 5}}
    semantics: *semantics
    sweep: *inlier_ratios
  # Evidence: fewer than 3 observations within 5 keyframes and at least 2 views contradicting it.
  - name: contradicted_2
    mapper: surfel
    options: {pruning: {rule: contradicted, min_observations: 3, window_keyframes: 5,
                        min_contradictions: 2}}
    semantics: *semantics
    sweep: *inlier_ratios
seeds: [1, 2, 3]
metrics: [geometry, semantics, class_area, runtime]
# Monte-Carlo density of the scored surface: 1 cm sample spacing resolves the 2 cm threshold and
# moves the quickstart reef's completeness by 0.2 points against the default 5e4/m², at a third of
# the scoring time.
evaluation:
  geometry: {sampling: {density_per_m2: 1.0e4}}
  class_area: {sampling: {density_per_m2: 1.0e4}}
table:
  metrics:
    - accuracy
    - completeness@2cm
    - precision@2cm
    - F@2cm
    - mIoU
    - class area error
