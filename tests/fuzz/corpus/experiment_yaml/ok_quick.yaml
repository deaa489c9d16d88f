experiment: fuzz
definitions:
  base: &base {mapper: voxel, options: {voxel_size_m: 0.1}}
datasets:
  - name: flat
    generate: scene.yaml
    overrides: {trajectory.frames: 2}
    sweep: {depth_noise.preset: [none, kinect_v1]}
methods:
  - <<: *base
    name: vox
  - {name: octo, mapper: octomap, options: {resolution_m: 0.1}, semantics: {model: multiclass_logodds}}
  - name: surfel
    mapper: surfel
    sweep: {semantics.model: [binary_logodds, bayesian]}
seeds: [1, 2]
metrics: [geometry, runtime]
table: {rows: dataset/method, metrics: [accuracy, {name: n, pointer: /runtime/num_frames, better: higher}]}
