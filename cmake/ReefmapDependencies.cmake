# Every dependency comes from a Debian 12 package installed by scripts/install_deps.sh.
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# Debian ships OpenCVConfig.cmake only in the all-modules libopencv-dev; the three module
# packages we install carry headers and libraries, so fall back to plain imported targets.
find_package(OpenCV 4 QUIET COMPONENTS core imgproc imgcodecs)
if(NOT OpenCV_FOUND)
  find_path(REEFMAP_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
  foreach(module core imgproc imgcodecs)
    find_library(REEFMAP_OPENCV_${module}_LIBRARY opencv_${module} REQUIRED)
    add_library(opencv_${module} SHARED IMPORTED)
    set_target_properties(opencv_${module} PROPERTIES
      IMPORTED_LOCATION ${REEFMAP_OPENCV_${module}_LIBRARY}
      INTERFACE_INCLUDE_DIRECTORIES ${REEFMAP_OPENCV_INCLUDE_DIR})
  endforeach()
  message(STATUS "reefmap: OpenCV from ${REEFMAP_OPENCV_INCLUDE_DIR} (module packages)")
endif()
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(embree 3 REQUIRED)
find_package(assimp REQUIRED)
find_package(Ceres 2 REQUIRED)
find_package(octomap REQUIRED)
# Known packaging trap: PCL pulls VTK, whose exported targets need MPI::MPI_C.
find_package(MPI COMPONENTS C)
find_package(PCL 1.10 REQUIRED COMPONENTS common io kdtree search filters)

if(REEFMAP_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(REEFMAP_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

set(REEFMAP_HAVE_OPEN3D OFF)
if(REEFMAP_WITH_OPEN3D)
  find_package(Open3D QUIET)
  if(Open3D_FOUND)
    set(REEFMAP_HAVE_OPEN3D ON)
  endif()
endif()
message(STATUS "reefmap: Open3D peer ${REEFMAP_HAVE_OPEN3D}")

# octomap's config exports plain variables; wrap them in one imported target.
if(NOT TARGET reefmap_octomap)
  add_library(reefmap_octomap INTERFACE)
  target_include_directories(reefmap_octomap SYSTEM INTERFACE ${OCTOMAP_INCLUDE_DIRS})
  target_link_libraries(reefmap_octomap INTERFACE ${OCTOMAP_LIBRARIES})
endif()
