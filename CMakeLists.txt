cmake_minimum_required(VERSION 3.16)
# C is needed: PCL pulls VTK, whose targets need MPI's C bindings (a known packaging trap of Debian's PCL).
project(reefmap VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

option(REEFMAP_BUILD_TESTS "Build the GoogleTest suites" ON)
option(REEFMAP_BUILD_BENCH "Build the Google Benchmark binaries" ON)
option(REEFMAP_WITH_OPEN3D "Build the Open3D TSDF peer when libopen3d-dev is present" ON)
# Hardening builds (scripts/build_hardening.sh): AddressSanitizer + UndefinedBehaviorSanitizer
# for the whole tree, and the libFuzzer harnesses of tests/fuzz/ (clang only).
option(REEFMAP_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(REEFMAP_FUZZ "Build the libFuzzer harnesses of tests/fuzz/ (needs clang)" OFF)
if(REEFMAP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(REEFMAP_FUZZ AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "REEFMAP_FUZZ=ON needs clang (libFuzzer): configure with CXX=clang++")
endif()

find_program(REEFMAP_CCACHE ccache)
if(REEFMAP_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${REEFMAP_CCACHE})
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(ReefmapHelpers)
include(ReefmapDependencies)

# Where the CLI finds third_party_configs/ when REEFMAP_CONFIG_DIR is not set.
set(REEFMAP_THIRD_PARTY_CONFIG_DIR "${CMAKE_CURRENT_SOURCE_DIR}/third_party_configs")
set(REEFMAP_EXPERIMENT_CONFIG_DIR "${CMAKE_CURRENT_SOURCE_DIR}/experiments/configs")

add_subdirectory(core)
add_subdirectory(datasets)
add_subdirectory(eval)
add_subdirectory(experiments)
add_subdirectory(apps)

# `cmake --install build [--prefix P]`: the libraries (reefmap::core, ::navigation, ::datasets,
# ::eval, ::experiments, ::open3d_peer), their public headers and P/lib/cmake/reefmap/ for
# find_package(reefmap [COMPONENTS ...]) (examples/consumer uses it). The version is the one of
# project() above, which also writes reefmap/core/version.h.
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/reefmapConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/reefmapConfig.cmake INSTALL_DESTINATION ${REEFMAP_INSTALL_CMAKEDIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/reefmapConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/reefmapConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/reefmapConfigVersion.cmake
              cmake/ReefmapImportedTargets.cmake
        DESTINATION ${REEFMAP_INSTALL_CMAKEDIR})

if(REEFMAP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(REEFMAP_BUILD_BENCH)
  add_subdirectory(bench)
endif()
