reefmap_add_library(experiments
  PUBLIC reefmap::eval reefmap::navigation yaml-cpp
  PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(reefmap_experiments PRIVATE
  REEFMAP_EXPERIMENT_CONFIG_DIR="${REEFMAP_EXPERIMENT_CONFIG_DIR}")
if(TARGET reefmap_open3d_peer)
  target_link_libraries(reefmap_experiments PUBLIC reefmap_open3d_peer)
endif()
