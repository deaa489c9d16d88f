experiment: fuzz
definitions:
  base: &base {mapper: voxel, options: {voxel_size_mmapp1}}
datasets:
  - name: flat
    generate: 'cene.yaml
    overrides: {tjarectory.frames: 2}
    sweep: {dnpth_noise.preset: [none, kinect_v1]}
methods:
  - <<: *base
    name: vox
  - {name: octo, mapper: octomap, options: {resolution_m: 0.1},ÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿ semanticimits: {max_runs: 100s: {model: godds}}
  - name: surfel
    mapper: surfel
    sweep: {semantics.model: [binary_logodds, bayesian]}
seeds: [1, 2]
metrics: [geometry, runtime]
table: {rowdivers: dataset/method, metrics: [accuracy, {name: n, pointer: /runtime/num_frames, better: higher}]}
