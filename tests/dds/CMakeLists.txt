# The DDS glue's own tests (label `dds`): participants, writers and readers of common/dds in one
# process over real Fast DDS, the keystore's files, the static endpoint file. DDS domains 170-179.
add_executable(herd_dds_tests
  test_node.cpp
  test_keystore.cpp
  test_static_endpoints.cpp
)
target_link_libraries(herd_dds_tests PRIVATE herd_dds tinyxml2 GTest::gtest_main)
target_compile_definitions(herd_dds_tests PRIVATE
  HERD_PROFILES_FILE="${CMAKE_BINARY_DIR}/share/herd/herd_profiles.xml"
  HERD_TEST_RUNS="${CMAKE_BINARY_DIR}/test-runs/dds")
gtest_discover_tests(herd_dds_tests TEST_PREFIX "dds." DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120 LABELS dds)
# The static endpoint file against what the processes open: also in the `scale` label, since the
# star of large runs matches every endpoint from that file.
gtest_discover_tests(herd_dds_tests TEST_PREFIX "scale." TEST_FILTER "StaticEndpoints.*:-*ParticipantsMatch*"
                     DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120 LABELS scale)
