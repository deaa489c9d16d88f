include(GNUInstallDirs)
set(REEFMAP_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/reefmap)

# reefmap_install_library(<target> <name>): installs the library as reefmap::<name>, in an export
# set of its own (reefmap-<name>-targets.cmake), so that reefmapConfig.cmake loads only the
# layers a consumer asks for (cmake/reefmapConfig.cmake.in).
function(reefmap_install_library target name)
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  install(TARGETS ${target} EXPORT reefmap_${name}_targets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(EXPORT reefmap_${name}_targets NAMESPACE reefmap:: FILE reefmap-${name}-targets.cmake
          DESTINATION ${REEFMAP_INSTALL_CMAKEDIR})
endfunction()

# reefmap_add_library(<name> PUBLIC <deps...> PRIVATE <deps...>): the library reefmap::<name>
# (target reefmap_<name>) of the calling folder: sources are every .cpp below ./src, public
# headers live in ./include/reefmap/<layer>/. One per layer folder (core, datasets, eval,
# experiments), and one per separately linked part of a layer (core/navigation). `cmake
# --install` installs it with its headers, less every internal/ folder (headers public for the
# project's tests and benchmarks only).
function(reefmap_add_library name)
  cmake_parse_arguments(ARG "" "" "PUBLIC;PRIVATE" ${ARGN})
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
  set(target reefmap_${name})
  set(include_dirs $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                   $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  if(NOT sources)
    # A module with headers only so far: an interface target keeps the dependency chain intact.
    add_library(${target} INTERFACE)
    target_include_directories(${target} INTERFACE ${include_dirs})
    target_link_libraries(${target} INTERFACE ${ARG_PUBLIC})
  else()
    add_library(${target} ${sources})
    target_include_directories(${target} PUBLIC ${include_dirs}
                                         PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
    target_link_libraries(${target} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE})
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wno-unused-parameter)
  endif()
  add_library(reefmap::${name} ALIAS ${target})
  reefmap_install_library(${target} ${name})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
          PATTERN internal EXCLUDE)
endfunction()

# reefmap_add_test_dir(<dir> <libs...>): one GoogleTest executable per test folder,
# named test_<path with _>, built from every test_*.cpp in that folder and linked with <libs>.
function(reefmap_add_test_dir dir)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/test_*.cpp)
  if(NOT sources)
    return()
  endif()
  string(REPLACE "/" "_" name "test_${dir}")
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
  target_compile_options(${name} PRIVATE -Wall -Wextra -Wno-unused-parameter)
  gtest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                       DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()
