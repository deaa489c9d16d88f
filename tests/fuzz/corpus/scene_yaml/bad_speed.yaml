scene: flat_seabed
trajectory: {type: line, speed_mps: 1e-12, start_m: [0,0,2], end_m: [10,0,2]}
