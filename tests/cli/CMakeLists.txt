# Unit tests of herd_cli, the parts of the user's command (label cli-unit): real child processes
# where the supervisor is under test, no DDS traffic.
add_executable(herd_cli_tests
  test_supervisor.cpp
  test_run_steps.cpp
)
target_link_libraries(herd_cli_tests PRIVATE herd_cli GTest::gmock GTest::gtest_main)
target_compile_definitions(herd_cli_tests PRIVATE
  HERD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(herd_cli_tests DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120 LABELS cli-unit)
