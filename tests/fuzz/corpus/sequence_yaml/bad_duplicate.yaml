format: reefmap_sequence
format: reefmap_sequence
version: 1
