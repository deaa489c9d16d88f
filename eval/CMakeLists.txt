reefmap_add_library(eval
  PUBLIC reefmap::datasets
  PRIVATE nlohmann_json::nlohmann_json embree)
