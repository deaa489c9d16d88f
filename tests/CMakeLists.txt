# Shared helpers of the suites, one library per layer, so that each test folder links only the
# layer it tests and the build enforces the layering: core (temporary folders, child processes,
# expected-vs-actual checks, synthetic frames), datasets (TUM RGB-D and ICL-NUIM folder writers),
# experiments (the label-free copies of a generated sequence).
add_library(reefmap_test_support_core STATIC
  support/temp_dir.cpp support/process.cpp support/fixtures.cpp)
target_include_directories(reefmap_test_support_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(reefmap_test_support_core PUBLIC reefmap::core GTest::gtest)
target_compile_definitions(reefmap_test_support_core PUBLIC
  REEFMAP_CLI_PATH="$<TARGET_FILE:reefmap>"
  REEFMAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_library(reefmap_test_support_datasets STATIC support/sequence_fixtures.cpp)
target_link_libraries(reefmap_test_support_datasets PUBLIC reefmap_test_support_core
                      reefmap::datasets)
add_library(reefmap_test_support_experiments STATIC support/label_free.cpp)
target_link_libraries(reefmap_test_support_experiments PUBLIC reefmap_test_support_datasets
                      reefmap::experiments)

# One executable per test folder, mirroring the module tree (tests/core/surfel → test_core_surfel),
# linked with the library of the folder's layer (its first path component) and nothing above it:
# a test of core/navigation links reefmap::navigation besides the core, a CLI test (tests/apps)
# or a fuzz replay the whole stack. A test that needs a higher layer's files or generator lives
# in that layer's folder (tests/datasets/mapping maps rendered scenes with the core mappers).
set(reefmap_test_libs_core reefmap_test_support_core)
set(reefmap_test_libs_datasets reefmap_test_support_datasets)
set(reefmap_test_libs_eval reefmap_test_support_datasets reefmap::eval)
set(reefmap_test_libs_experiments reefmap_test_support_experiments)
set(reefmap_test_libs_apps reefmap_test_support_experiments)
set(reefmap_test_libs_fuzz reefmap_test_support_experiments)
file(GLOB_RECURSE test_files CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
     ${CMAKE_CURRENT_SOURCE_DIR}/*/test_*.cpp)
set(test_dirs "")
foreach(f ${test_files})
  get_filename_component(d ${f} DIRECTORY)
  list(APPEND test_dirs ${d})
endforeach()
list(REMOVE_DUPLICATES test_dirs)
foreach(d ${test_dirs})
  string(REGEX REPLACE "/.*" "" layer ${d})
  if(NOT DEFINED reefmap_test_libs_${layer})
    message(FATAL_ERROR "tests/${d}: no layer named ${layer} (tests/CMakeLists.txt)")
  endif()
  set(libs ${reefmap_test_libs_${layer}})
  if(d STREQUAL "core/navigation")
    list(APPEND libs reefmap::navigation)
  endif()
  reefmap_add_test_dir(${d} ${libs})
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
# The Mapper property suite (tests/core/baselines/mapper_cases.h) runs over the Open3D peer too.
if(TARGET reefmap_open3d_peer)
  foreach(t test_core_baselines test_datasets_map_io)
    if(TARGET ${t})
      target_link_libraries(${t} PRIVATE reefmap_open3d_peer)
    endif()
  endforeach()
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

# scripts/run_shards.sh (the paper's sweeps): every shard runs with the options given, and a
# failed shard fails the script with its log. A few seconds (no mapping: --dry-run).
add_test(NAME smoke_run_shards
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/smoke/run_shards_test.sh $<TARGET_FILE:reefmap>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/smoke_run_shards)
set_tests_properties(smoke_run_shards PROPERTIES TIMEOUT 300 PASS_REGULAR_EXPRESSION "PASS: ")

# The installed package (tests/install/consumer_test.sh): `cmake --install` of this build into a
# fresh prefix, then examples/consumer configured with find_package(reefmap) and this build's
# compilers, built and run against that prefix alone. About 35 s on 2 cores (the consumer is one
# .cpp). Not in the sanitizer and fuzzing builds, whose instrumented libraries only link into
# binaries built with the same flags.
if(NOT REEFMAP_SANITIZE AND NOT REEFMAP_FUZZ)
  add_test(NAME install_consumer
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/consumer_test.sh ${PROJECT_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/install_consumer
                   ${CMAKE_C_COMPILER} ${CMAKE_CXX_COMPILER})
  set_tests_properties(install_consumer PROPERTIES
    LABELS install TIMEOUT 900 PASS_REGULAR_EXPRESSION "PASS: ")
endif()
