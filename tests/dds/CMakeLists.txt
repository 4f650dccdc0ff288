# The DDS glue's own tests (label `dds`): participants, writers and readers of common/dds in one
# process over real Fast DDS, the keystore's files, the static endpoint file. DDS domains 170-179.
add_executable(herd_dds_tests
  test_node.cpp
  test_keystore.cpp
  test_static_endpoints.cpp
  test_fault_transport.cpp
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

# A world whose constructor throws while another process floods its readers (label dds; meant
# for the ASan build, scripts/sanitize.sh). Domain 177.
add_executable(herd-test-hello-flood hello_flood.cpp)
target_link_libraries(herd-test-hello-flood PRIVATE herd_dds)
add_executable(herd_world_lifetime_tests test_world_lifetime.cpp)
target_link_libraries(herd_world_lifetime_tests PRIVATE herd_world GTest::gtest_main)
target_compile_definitions(herd_world_lifetime_tests PRIVATE
  HERD_PROFILES_FILE="${CMAKE_BINARY_DIR}/share/herd/herd_profiles.xml"
  HERD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  HERD_TEST_RUNS="${CMAKE_BINARY_DIR}/test-runs/dds"
  HERD_HELLO_FLOOD="$<TARGET_FILE:herd-test-hello-flood>")
add_dependencies(herd_world_lifetime_tests herd-test-hello-flood)
gtest_discover_tests(herd_world_lifetime_tests TEST_PREFIX "dds." DISCOVERY_TIMEOUT 30
                     PROPERTIES TIMEOUT 180 LABELS dds)
