format: reefmap_sequence
version: 1
camera: {fx: 525, fy: 525, cx: 319.5, cy: 239.5, width: 640, height: 480}
depth_scale: 5000
classes:
  - {id: 0, name: floor, colour: [150, 150, 150]}
  - {id: 1, name: blue_object, colour: [30, 60, 220]}
provenance: {generator: reefmap generate, spec: room_small.yaml, seed: "1"}
