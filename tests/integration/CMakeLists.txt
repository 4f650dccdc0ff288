# Integration tests: real processes over real Fast DDS. Each test uses its own DDS domain.
add_executable(herd_integration_tests
  harness.cpp
  test_runs.cpp
  test_sensing.cpp
  test_failures.cpp
)
target_link_libraries(herd_integration_tests PRIVATE herd_dds GTest::gtest_main)
target_compile_definitions(herd_integration_tests PRIVATE
  HERD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  HERD_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  HERD_PROFILES_FILE="${CMAKE_BINARY_DIR}/share/herd/herd_profiles.xml")
add_dependencies(herd_integration_tests herd herd-world herd-sheep herd-sheepdog)
gtest_discover_tests(herd_integration_tests DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 300 LABELS integration)
