reefmap_add_library(core
  PUBLIC Eigen3::Eigen opencv_core opencv_imgproc Threads::Threads
         Ceres::ceres reefmap_octomap)

# Optional external reference: Open3D's ScalableTSDFVolume behind the Mapper interface. Kept out
# of reefmap_core so that the core builds without Open3D.
if(REEFMAP_HAVE_OPEN3D)
  add_library(reefmap_open3d_peer STATIC open3d_peer/open3d_tsdf_mapper.cpp)
  add_library(reefmap::open3d_peer ALIAS reefmap_open3d_peer)
  target_link_libraries(reefmap_open3d_peer PUBLIC reefmap::core PRIVATE Open3D::Open3D)
  target_compile_definitions(reefmap_open3d_peer PUBLIC REEFMAP_HAVE_OPEN3D)
  target_compile_options(reefmap_open3d_peer PRIVATE -Wall -Wextra -Wno-unused-parameter)
endif()

# The SLIC kernels must give the same result as their reference implementation bit for bit (the
# tests compare assignments exactly); a fused multiply-add would change the rounding.
file(GLOB reefmap_slic_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/superpixel/*.cpp)
set_source_files_properties(${reefmap_slic_sources} PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
