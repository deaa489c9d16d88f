# Shared helpers for every suite (temporary folders, fixture writers, expected-vs-actual checks).
file(GLOB support_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_library(reefmap_test_support STATIC ${support_sources})
target_include_directories(reefmap_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(reefmap_test_support PUBLIC reefmap::experiments GTest::gtest)
target_compile_definitions(reefmap_test_support PUBLIC
  REEFMAP_CLI_PATH="$<TARGET_FILE:reefmap>"
  REEFMAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# One executable per test folder, mirroring the module tree (tests/core/surfel → test_core_surfel).
file(GLOB_RECURSE test_files CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
     ${CMAKE_CURRENT_SOURCE_DIR}/*/test_*.cpp)
set(test_dirs "")
foreach(f ${test_files})
  get_filename_component(d ${f} DIRECTORY)
  list(APPEND test_dirs ${d})
endforeach()
list(REMOVE_DUPLICATES test_dirs)
foreach(d ${test_dirs})
  reefmap_add_test_dir(${d} reefmap::experiments)
endforeach()
# The fuzz targets' replay test (tests/fuzz/test_fuzz_corpus.cpp) runs the targets themselves;
# with REEFMAP_FUZZ the libFuzzer binaries are built from the same targets.
if(TARGET test_fuzz)
  target_sources(test_fuzz PRIVATE fuzz/fuzz_targets.cpp)
  target_include_directories(test_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/datasets/src)
endif()
if(REEFMAP_FUZZ)
  add_subdirectory(fuzz)
endif()
# CLI tests run the built binary.
if(TARGET test_apps)
  add_dependencies(test_apps reefmap)
endif()
if(TARGET reefmap_open3d_peer AND TARGET test_core_baselines)
  target_link_libraries(test_core_baselines PRIVATE reefmap_open3d_peer)
endif()

# Smoke run of the README's main job: the quickstart experiment end to end (generation, three
# mappers, every metric, the table). About a minute on 2 cores.
add_test(NAME smoke_quickstart_experiment
         COMMAND sh -c "rm -rf smoke_runs && $<TARGET_FILE:reefmap> run ${PROJECT_SOURCE_DIR}/experiments/configs/quickstart.yaml --runs smoke_runs --quiet"
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(smoke_quickstart_experiment PROPERTIES
  TIMEOUT 900 PASS_REGULAR_EXPRESSION "\\| room \\| surfel \\|")

# Sweeps under a real scheduler (tests/cluster/): a 4-task Slurm job array with its afterok
# merge job on a single-node Slurm the test starts and stops, and the same sweep through GNU
# parallel; each merged table must equal the unsharded run's. Off by default (they need
# scripts/install_cluster_test_deps.sh and root); .ci/run turns them on and runs `ctest -L cluster`.
option(REEFMAP_CLUSTER_TESTS "Register the Slurm and GNU parallel sweep tests (CTest label cluster)" OFF)
if(REEFMAP_CLUSTER_TESTS)
  foreach(kind slurm parallel)
    add_test(NAME cluster_${kind}_sweep
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cluster/${kind}_sweep_test.sh
                     $<TARGET_FILE:reefmap> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cluster_${kind})
    set_tests_properties(cluster_${kind}_sweep PROPERTIES
      LABELS cluster TIMEOUT 1800 RUN_SERIAL TRUE PASS_REGULAR_EXPRESSION "PASS: ")
  endforeach()
endif()

# Smoke run of a 2-run slice of drift.yaml (surfel mapper with loop closure on the drifting room
# and reef): pose source odometry, pose graph and deformation end to end, and the table's two
# ATE columns finite. About half a minute on 2 cores.
add_test(NAME smoke_drift_experiment
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/smoke/drift_slice.sh $<TARGET_FILE:reefmap>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/smoke_drift)
set_tests_properties(smoke_drift_experiment PROPERTIES
  TIMEOUT 900 ENVIRONMENT "OMP_WAIT_POLICY=passive")
