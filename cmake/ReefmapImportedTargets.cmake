# The two imported targets reefmap's libraries link under their own names, made the same way by
# this build (ReefmapDependencies.cmake) and by an installed reefmapConfig.cmake, after OpenCV's
# headers and octomap's config were looked for.
#
# opencv_core, opencv_imgproc, opencv_imgcodecs: Debian ships OpenCVConfig.cmake only in the
# all-modules libopencv-dev; the three module packages carry headers and libraries, so without
# the config these are plain imported targets.
if(NOT OpenCV_FOUND)
  find_path(REEFMAP_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
  foreach(module core imgproc imgcodecs)
    if(NOT TARGET opencv_${module})
      find_library(REEFMAP_OPENCV_${module}_LIBRARY opencv_${module} REQUIRED)
      add_library(opencv_${module} SHARED IMPORTED)
      set_target_properties(opencv_${module} PROPERTIES
        IMPORTED_LOCATION ${REEFMAP_OPENCV_${module}_LIBRARY}
        INTERFACE_INCLUDE_DIRECTORIES ${REEFMAP_OPENCV_INCLUDE_DIR})
    endif()
  endforeach()
endif()
# reefmap_octomap: octomap's config exports plain variables; one imported target wraps them.
if(NOT TARGET reefmap_octomap)
  add_library(reefmap_octomap INTERFACE IMPORTED)
  set_target_properties(reefmap_octomap PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${OCTOMAP_INCLUDE_DIRS}"
    INTERFACE_LINK_LIBRARIES "${OCTOMAP_LIBRARIES}")
endif()
