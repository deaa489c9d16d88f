# Thesis §4.5 / Fig. 4.5: the room with blue objects, a colour-threshold segmentation of the RGB
# image (blue → blue_object, everything else → floor, i.e. "not blue") and binary log-odds
# fusion (eq. 4.10). The room is rendered as a camera sees it — daylight, a ceiling lamp with
# inverse-square fall-off, glossy highlights, shot and read noise on a Bayer sensor — and holds
# four distractors of blue-like colour (other_object), so the threshold errs per frame: dark
# blue sides fall below its value floor, highlights below its saturation floor, noise and
# demosaicing fringe the edges, distractors cross into its band. metrics.json reports
# blue_object's precision, recall and IoU per frame (frame_segmentation) and in the map
# (map_semantics); `reefmap map … --per-class` writes the blue surfels as their own PLY, as in
# the figure. Two variants: the correct ±2.944 and the thesis' printed ±2.994.
#   ./build/reefmap run experiments/configs/thesis_fig45.yaml
experiment: thesis_fig45
definitions:
  colour: &colour {source: colour_threshold, object_class: blue_object, background_class: floor}
datasets:
  - name: room
    generate: scenes/room_small.yaml
    overrides: {scene_options.distractor_objects: 4}
methods:
  - name: surfel_binary
    mapper: surfel
    semantics: {model: binary_logodds, class_of_interest: blue_object}
    segmentation: *colour
  - name: surfel_binary_thesis_printed
    mapper: surfel
    semantics: {model: binary_logodds, class_of_interest: blue_object, ism_log_odds: thesis_printed}
    segmentation: *colour
seeds: [1]
metrics: [geometry, semantics, runtime]
# The thesis reports how well the blue objects are found: precision, recall and IoU of
# blue_object (%), per frame (the colour threshold's pixels against the ground truth) and fused
# (the map's elements, area-weighted), next to geometry and the fusion gain (both labelled on
# the same pixels, so the two sides compare). Speed is the quickstart's column: both variants
# run the same code, so a difference in frame time here would only be the machine's load.
table:
  metrics:
    - accuracy
    - F@2cm
    - {name: frame blue precision, pointer: /frame_segmentation/per_pixel/per_class/blue_object/precision,
       unit: "%", scale: 100, better: higher, decimals: 1}
    - {name: frame blue recall, pointer: /frame_segmentation/per_pixel/per_class/blue_object/recall,
       unit: "%", scale: 100, better: higher, decimals: 1}
    - {name: frame blue IoU, pointer: /frame_segmentation/per_pixel/per_class/blue_object/iou,
       unit: "%", scale: 100, better: higher, decimals: 1}
    - {name: map blue precision, pointer: /map_semantics/area_weighted/per_class/blue_object/precision,
       unit: "%", scale: 100, better: higher, decimals: 1}
    - {name: map blue recall, pointer: /map_semantics/area_weighted/per_class/blue_object/recall,
       unit: "%", scale: 100, better: higher, decimals: 1}
    - {name: map blue IoU, pointer: /map_semantics/area_weighted/per_class/blue_object/iou,
       unit: "%", scale: 100, better: higher, decimals: 1}
    - fusion gain
