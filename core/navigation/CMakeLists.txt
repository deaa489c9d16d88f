# reefmap::navigation: headers reefmap/core/navigation/*.h (core layer), sources ./src. Linked by
# the simulation of experiments/simulate, the CLI and the navigation tests; no mapping code uses it.
reefmap_add_library(navigation PUBLIC reefmap::core Ceres::ceres)
