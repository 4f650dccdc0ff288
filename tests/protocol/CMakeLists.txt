# The protocol's responses through real processes: herd-rogue-agent breaks the protocol one way
# at a time beside `herd run --external`; each test checks the response docs/protocol.md gives.
add_executable(herd-rogue-agent rogue_agent.cpp)
target_link_libraries(herd-rogue-agent PRIVATE herd_agent)

add_executable(herd_protocol_tests test_protocol.cpp)
target_link_libraries(herd_protocol_tests PRIVATE herd_test_harness herd_dds GTest::gtest_main)
target_compile_definitions(herd_protocol_tests PRIVATE
  HERD_PROFILES_FILE="${CMAKE_BINARY_DIR}/share/herd/herd_profiles.xml")
add_dependencies(herd_protocol_tests herd herd-world herd-sheep herd-sheepdog herd-rogue-agent)
# Domains 150-154, shared with the --external and SDK tests: one at a time.
gtest_discover_tests(herd_protocol_tests DISCOVERY_TIMEOUT 30
                     PROPERTIES TIMEOUT 300 LABELS "integration;protocol" RUN_SERIAL TRUE)
