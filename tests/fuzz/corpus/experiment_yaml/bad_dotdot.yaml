experiment: ..
datasets: [{name: a, generate: scene.yaml}]
methods: [{mapper: voxel}]
