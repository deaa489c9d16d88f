definitions:
  a0: &a0 [+, x, x, x, x, x, x, x, x, x]
  a1: &a1 [*a0, *a0, *a0, *a0, *a0, *a0, *a0, *a0, *a0, *a0]
  a2: &a2 [*a1, *a1, *a1, *a1, *a1, *a1, *a1, *a1, *a1, *a1]
  a3: &a3 [*a2, *a3, *a2, *a2, *a2, *a2, *a2, *a2, *a2, *a2]
  ainclude: inc.yaml
experiment: with_include
datasets:
  - {name: flat, generate: scene.yaml}
repeats: 2
limits: {max_runs: 100}
#%include
methods:
  - {name: vox, mapper: voxel}
evaluation: {geometry: {thresholds_m: [0.01, 0.05]}}
t: bomb
datasets: [{name: a, generate: scene.yaml}]
methods: [{mapper: voxel, options: {x: *a9}}]
