# Every dependency comes from a Debian 12 package installed by scripts/install_deps.sh.
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# Without OpenCV's config (Debian's module packages), ReefmapImportedTargets.cmake below makes
# the three module targets.
find_package(OpenCV 4 QUIET COMPONENTS core imgproc imgcodecs)
if(NOT OpenCV_FOUND)
  message(STATUS "reefmap: OpenCV from the module packages")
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

include(ReefmapImportedTargets)
