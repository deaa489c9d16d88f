# libFuzzer binaries (REEFMAP_FUZZ=ON, clang): fuzz_<target> for every target of fuzz_targets.h.
# The parsers' libraries get libFuzzer's coverage instrumentation; scripts/fuzz.sh runs them.
foreach(lib reefmap_core reefmap_navigation reefmap_datasets reefmap_experiments)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link)
endforeach()

add_library(reefmap_fuzz_targets STATIC fuzz_targets.cpp)
target_include_directories(reefmap_fuzz_targets PUBLIC ${PROJECT_SOURCE_DIR}/tests
                           PRIVATE ${PROJECT_SOURCE_DIR}/datasets/src)
target_link_libraries(reefmap_fuzz_targets PUBLIC reefmap::experiments)
target_compile_options(reefmap_fuzz_targets PRIVATE -fsanitize=fuzzer-no-link)

set(REEFMAP_FUZZ_TARGETS tum_index tum_trajectory sequence_yaml icl_raw png npy ply_mesh
    experiment_yaml scene_yaml mission_yaml class_map)
foreach(name ${REEFMAP_FUZZ_TARGETS})
  add_executable(fuzz_${name} fuzz_main.cpp)
  target_compile_definitions(fuzz_${name} PRIVATE REEFMAP_FUZZ_TARGET="${name}")
  target_link_libraries(fuzz_${name} PRIVATE reefmap_fuzz_targets)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
list(TRANSFORM REEFMAP_FUZZ_TARGETS PREPEND fuzz_ OUTPUT_VARIABLE fuzz_binaries)
add_custom_target(fuzz_all DEPENDS ${fuzz_binaries})
