file(GLOB_RECURSE reefmap_cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(reefmap ${reefmap_cli_sources})
target_include_directories(reefmap PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(reefmap PRIVATE reefmap::experiments CLI11::CLI11 yaml-cpp)
target_compile_options(reefmap PRIVATE -Wall -Wextra -Wno-unused-parameter)
# ./build/reefmap, as the README's commands use it.
set_target_properties(reefmap PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
