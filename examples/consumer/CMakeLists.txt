# A project outside reefmap's tree that uses the installed library:
#   cmake --install build --prefix /opt/reefmap
#   cmake -S examples/consumer -B consumer-build -DCMAKE_PREFIX_PATH=/opt/reefmap
#   cmake --build consumer-build && consumer-build/map_room out.ply
# CTest runs exactly this (tests/install/consumer_test.sh, label install).
cmake_minimum_required(VERSION 3.16)
project(reefmap_consumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

# A mapping-only user asks for the layers it uses: the mapper (core) and the scenes, renderer
# and map files (datasets). The navigation library (the NMPC) is not part of them.
find_package(reefmap 0.1 REQUIRED COMPONENTS datasets)
if(TARGET reefmap::navigation)
  message(FATAL_ERROR "find_package(reefmap COMPONENTS datasets) loaded reefmap::navigation")
endif()
add_executable(map_room map_room.cpp)
target_link_libraries(map_room PRIVATE reefmap::datasets)

# Without COMPONENTS every installed library is found, the whole stack included.
find_package(reefmap 0.1 REQUIRED)
foreach(component core navigation datasets eval experiments)
  if(NOT TARGET reefmap::${component})
    message(FATAL_ERROR "find_package(reefmap) did not import reefmap::${component}")
  endif()
endforeach()
