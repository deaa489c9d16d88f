reefmap_add_library(datasets
  PUBLIC reefmap::core opencv_imgcodecs
  PRIVATE yaml-cpp embree assimp::assimp ${PCL_LIBRARIES})
target_include_directories(reefmap_datasets SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(reefmap_datasets PRIVATE
  REEFMAP_THIRD_PARTY_CONFIG_DIR="${REEFMAP_THIRD_PARTY_CONFIG_DIR}")
