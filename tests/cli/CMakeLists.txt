# Unit tests of herd_cli, the parts of the user's command (label cli-unit): real child processes
# where the supervisor is under test, no DDS traffic.
add_executable(herd_cli_tests
  test_supervisor.cpp
  test_domain_lock.cpp
  test_run_steps.cpp
  test_sweep.cpp
)
target_link_libraries(herd_cli_tests PRIVATE herd_cli GTest::gmock GTest::gtest_main)
target_compile_definitions(herd_cli_tests PRIVATE
  HERD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(herd_cli_tests DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120 LABELS cli-unit)

# The statistics of a sweep's tables and plots (scripts/sweep_stats.py): Wilson interval, quartiles.
add_test(NAME sweep_stats COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_sweep_stats.py)
set_tests_properties(sweep_stats PROPERTIES LABELS cli-unit TIMEOUT 60)
