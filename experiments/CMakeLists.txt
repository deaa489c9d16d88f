reefmap_add_library(experiments
  PUBLIC reefmap::eval reefmap::navigation yaml-cpp
  PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(reefmap_experiments PRIVATE
  REEFMAP_EXPERIMENT_CONFIG_DIR="${REEFMAP_EXPERIMENT_CONFIG_DIR}")
if(TARGET reefmap_open3d_peer)
  target_link_libraries(reefmap_experiments PUBLIC reefmap_open3d_peer)
endif()

# BuildCommit() (reefmap/experiments/build_info.h): regenerated at every build, rewritten only
# when the checkout's commit or its modified state changes.
set(reefmap_build_commit_cpp ${CMAKE_CURRENT_BINARY_DIR}/generated/build_commit.cpp)
add_custom_target(reefmap_build_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${reefmap_build_commit_cpp}
          -P ${PROJECT_SOURCE_DIR}/cmake/ReefmapBuildCommit.cmake
  BYPRODUCTS ${reefmap_build_commit_cpp}
  COMMENT "Recording the source commit"
  VERBATIM)
target_sources(reefmap_experiments PRIVATE ${reefmap_build_commit_cpp})
add_dependencies(reefmap_experiments reefmap_build_commit)
