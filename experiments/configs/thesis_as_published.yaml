# Chapter 4 of the thesis as published next to reefmap's defaults, on the room with blue
# objects (§4.5): the published semantic surfel mapper (colour-threshold masks, binary log-odds
# with the inverse sensor model's printed ±2.994) against the same mapper with the log-odds
# computed from its probabilities (±2.944, reefmap's default), and against reefmap's default
# multi-class log-odds fed the sequence's noisy per-pixel labels. Eq. 4.10's printed "+ l0"
# equals eq. 4.9's "− l0" for the thesis' prior l0 = 0, so the prior stays 0 in all three.
# The navigation side of the thesis as published is in missions/*_as_published.yaml.
#   ./build/reefmap run experiments/configs/thesis_as_published.yaml
experiment: thesis_as_published
definitions:
  colour: &colour {source: colour_threshold, object_class: blue_object, background_class: floor}
datasets:
  - {name: room, generate: scenes/room_small.yaml}
methods:
  - name: published
    mapper: surfel
    semantics: {model: binary_logodds, class_of_interest: blue_object, ism_log_odds: thesis_printed,
                prior_log_odds: 0.0}
    segmentation: *colour
  - name: reefmap_binary
    mapper: surfel
    semantics: {model: binary_logodds, class_of_interest: blue_object, ism_log_odds: from_probabilities}
    segmentation: *colour
  - name: reefmap_multiclass
    mapper: surfel
    semantics: {model: multiclass_logodds}
seeds: [1, 2, 3]
metrics: [geometry, semantics, runtime]
# The colour-threshold rows read a blue precision of exactly 100 %: on this room (no
# distractors) the threshold's false blue pixels, about 2 % of its blue ones (noise, demosaicing
# fringes and highlights on the objects' edges), are too scattered to win any superpixel's
# majority vote, so the map gets no blue vote where there is no blue. The columns beside it
# show what the 100 % is computed from: the frames' own precision, the blue-labelled area on
# non-blue surface (0 m², out of the ≈ 4 m² labelled blue) and the blue-labelled area too far
# from any observed surface to be scored at all (in no precision; geometry's counts it). The multi-class row's blue recall of exactly
# 100 % is the mirror image: the sequence's labels grow blue by 2 px (the spec's over-eager
# detector), so no blue surface goes without blue votes (blue false negative 0 m²).
table:
  metrics:
    - accuracy
    - F@2cm
    - {name: frame blue precision, pointer: /frame_segmentation/per_pixel/per_class/blue_object/precision,
       unit: "%", scale: 100, better: higher, decimals: 1}
    - {name: blue precision, pointer: /map_semantics/area_weighted/per_class/blue_object/precision,
       unit: "%", scale: 100, better: higher, decimals: 1}
    - {name: blue false positive, pointer: /map_semantics/area_weighted/per_class/blue_object/false_positive,
       unit: "m²", better: lower, decimals: 3}
    - {name: blue off surface, pointer: /map_semantics/unmatched_area_m2_by_label/blue_object,
       unit: "m²", better: lower, decimals: 3}
    - {name: blue recall, pointer: /map_semantics/area_weighted/per_class/blue_object/recall,
       unit: "%", scale: 100, better: higher, decimals: 1}
    - {name: blue false negative, pointer: /map_semantics/area_weighted/per_class/blue_object/false_negative,
       unit: "m²", better: lower, decimals: 3}
    - {name: blue IoU, pointer: /map_semantics/area_weighted/per_class/blue_object/iou,
       unit: "%", scale: 100, better: higher, decimals: 1}
    - mIoU
    - frame time
