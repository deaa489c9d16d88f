include: inc.yaml
experiment: with_include
datasets:
  - {name: flat, generate: scene.yaml}
repeats: 2
limits: {max_runs: 100}
#%include
methods:
  - {name: vox, mapper: voxel}
evaluation: {geometry: {thresholds_m: [0.01, 0.05]}}
