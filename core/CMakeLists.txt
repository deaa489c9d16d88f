reefmap_add_library(core
  PUBLIC Eigen3::Eigen opencv_core opencv_imgproc Threads::Threads
         Ceres::ceres reefmap_octomap)

# reefmap/core/version.h from the project's version (the top-level CMakeLists.txt).
set(reefmap_generated_include ${CMAKE_CURRENT_BINARY_DIR}/generated/include)
configure_file(version.h.in ${reefmap_generated_include}/reefmap/core/version.h @ONLY)
target_include_directories(reefmap_core PUBLIC $<BUILD_INTERFACE:${reefmap_generated_include}>)
install(FILES ${reefmap_generated_include}/reefmap/core/version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/reefmap/core)

# The SLIC kernels must give the same result as their reference implementation bit for bit (the
# tests compare assignments exactly); a fused multiply-add would change the rounding.
file(GLOB reefmap_slic_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/superpixel/*.cpp)
set_source_files_properties(${reefmap_slic_sources} PROPERTIES COMPILE_OPTIONS -ffp-contract=off)

# Closed-loop navigation (AUV and multirotor models, controllers, the NMPC, missions): a library
# of its own in the core layer, so that mapping code links without it (reefmap::navigation).
add_subdirectory(navigation)

# Optional external reference: Open3D's ScalableTSDFVolume behind the Mapper interface. Kept out
# of reefmap_core so that the core builds without Open3D.
if(REEFMAP_HAVE_OPEN3D)
  add_library(reefmap_open3d_peer STATIC open3d_peer/open3d_tsdf_mapper.cpp)
  add_library(reefmap::open3d_peer ALIAS reefmap_open3d_peer)
  target_link_libraries(reefmap_open3d_peer PUBLIC reefmap::core PRIVATE Open3D::Open3D)
  target_compile_definitions(reefmap_open3d_peer PUBLIC REEFMAP_HAVE_OPEN3D)
  target_compile_options(reefmap_open3d_peer PRIVATE -Wall -Wextra -Wno-unused-parameter)
  reefmap_install_library(reefmap_open3d_peer open3d_peer)
endif()
