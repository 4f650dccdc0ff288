# Integration tests: real processes over real Fast DDS. Each test uses its own DDS domain.
# The harness (starting the real binaries) and the sensing check are shared with tests/interop.
add_library(herd_test_harness STATIC harness.cpp sensing_check.cpp external_run.cpp)
target_include_directories(herd_test_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(herd_test_harness PUBLIC herd_core nlohmann_json::nlohmann_json GTest::gtest)
target_compile_definitions(herd_test_harness PRIVATE
  HERD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  HERD_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")

add_executable(herd_integration_tests
  test_runs.cpp
  test_sensing.cpp
  test_failures.cpp
  test_faults.cpp
  test_statistics.cpp
  test_state.cpp
  test_recovery.cpp
  test_transport.cpp
  test_strategies.cpp
  test_external.cpp
  test_simtime.cpp
  test_teardown.cpp
  test_reports.cpp
)
target_link_libraries(herd_integration_tests PRIVATE herd_test_harness herd_dds GTest::gtest_main)
target_compile_definitions(herd_integration_tests PRIVATE
  HERD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  HERD_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  HERD_PROFILES_FILE="${CMAKE_BINARY_DIR}/share/herd/herd_profiles.xml")
add_dependencies(herd_integration_tests herd herd-world herd-sheep herd-sheepdog)
gtest_discover_tests(herd_integration_tests DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 300 LABELS integration)

# Size: 36 sheep through real processes (`ctest -L scale` runs them alone). Each takes the machine.
add_executable(herd_scale_tests test_scale.cpp)
target_link_libraries(herd_scale_tests PRIVATE herd_test_harness herd_dds GTest::gtest_main)
add_dependencies(herd_scale_tests herd herd-world herd-sheep herd-sheepdog herd-static-endpoints)
gtest_discover_tests(herd_scale_tests DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 900 LABELS scale RUN_SERIAL TRUE)

# herd sweep end to end (4 runs of open_field, then a bad spec and a stopped sweep).
add_test(NAME sweep_smoke
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_test.sh $<TARGET_FILE:herd> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_BINARY_DIR}/test-runs/sweep)
set_tests_properties(sweep_smoke PROPERTIES LABELS integration TIMEOUT 900 RUN_SERIAL TRUE)

# herd sweep over delay_ms (simulated time) x strategy x 2 seeds, in process: a column per axis,
# cells that must differ do, max_time acts, plot_sweep.py draws any axis against any metric.
add_test(NAME sweep_axes
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_axes_test.sh $<TARGET_FILE:herd> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_BINARY_DIR}/test-runs/sweep_axes)
set_tests_properties(sweep_axes PROPERTIES LABELS integration TIMEOUT 300)

# herd run into a 60 kB tmpfs, in process and over DDS: exit 3 naming the file, never 0.
# Needs root and mount; skipped (77) otherwise.
add_test(NAME disk_full
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/disk_full_test.sh $<TARGET_FILE:herd> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_BINARY_DIR}/test-runs/disk_full 164)
set_tests_properties(disk_full PROPERTIES LABELS integration TIMEOUT 300 RUN_SERIAL TRUE SKIP_RETURN_CODE 77)

# One network namespace per process (scripts/netns-cluster.sh): multicast discovery, a discovery
# server, then 20 % loss. Needs root and `ip netns`; skipped (77) otherwise.
add_test(NAME netns_cluster
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/netns_test.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(netns_cluster PROPERTIES
  LABELS integration RUN_SERIAL TRUE TIMEOUT 600 SKIP_RETURN_CODE 77)

# The unicast star across namespaces (netns-cluster.sh --discovery star and auto at 64 sheep):
# the world's address the hub, static endpoints, multicast dropped; with 20 % loss too.
add_test(NAME netns_star
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/netns_star_test.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(netns_star PROPERTIES
  LABELS integration RUN_SERIAL TRUE TIMEOUT 600 SKIP_RETURN_CODE 77)

# The generated compose files: one service per process, valid for docker-compose (or, without it,
# for python3-yaml). No container is started.
add_test(NAME compose_file
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/compose_test.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(compose_file PROPERTIES LABELS integration TIMEOUT 120 SKIP_RETURN_CODE 77)

# The plot scripts on what a killed world leaves: a torn last line, skipped with a warning.
add_test(NAME torn_lines
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/torn_lines_test.sh $<TARGET_FILE:herd> ${CMAKE_BINARY_DIR}/share/herd
                 ${CMAKE_BINARY_DIR}/test-runs/torn_lines)
set_tests_properties(torn_lines PROPERTIES LABELS integration TIMEOUT 120 SKIP_RETURN_CODE 77)

# summary.json and checkpoint.json flushed to the disk (fsync of the file, rename, fsync of the
# directory) by the real processes of a run over DDS, seen through an LD_PRELOAD shim.
add_library(herd_fsync_shim SHARED fsync_shim.cpp)
target_link_libraries(herd_fsync_shim PRIVATE ${CMAKE_DL_LIBS})
add_test(NAME fsync_outputs
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fsync_test.sh $<TARGET_FILE:herd> $<TARGET_FILE:herd_fsync_shim>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/test-runs/fsync 143)
set_tests_properties(fsync_outputs PROPERTIES LABELS integration TIMEOUT 300)
add_dependencies(herd_integration_tests herd_fsync_shim)
