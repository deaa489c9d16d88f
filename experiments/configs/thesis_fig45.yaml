# Thesis §4.5 / Fig. 4.5: the room with blue objects, a colour-threshold segmentation of the RGB
# image (blue → blue_object, everything else → floor, i.e. "not blue") and binary log-odds
# fusion (eq. 4.10). metrics.json reports precision and recall of blue_object under
# map_semantics; `reefmap map … --per-class` writes the blue surfels as their own PLY, as in the
# figure. Two variants: the correct ±2.944 and the thesis' printed ±2.994.
#   ./build/reefmap run experiments/configs/thesis_fig45.yaml
experiment: thesis_fig45
definitions:
  colour: &colour {source: colour_threshold, object_class: blue_object, background_class: floor}
datasets:
  - {name: room, generate: scenes/room_small.yaml}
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
# The thesis reports how well the blue objects are found: precision and recall of blue_object
# (area-weighted, %), next to geometry and speed.
table:
  metrics:
    - accuracy
    - F@2cm
    - {name: blue precision, pointer: /map_semantics/area_weighted/per_class/blue_object/precision,
       unit: "%", scale: 100, better: higher, decimals: 1}
    - {name: blue recall, pointer: /map_semantics/area_weighted/per_class/blue_object/recall,
       unit: "%", scale: 100, better: higher, decimals: 1}
    - {name: blue IoU, pointer: /map_semantics/area_weighted/per_class/blue_object/iou,
       unit: "%", scale: 100, better: higher, decimals: 1}
    - frame time
