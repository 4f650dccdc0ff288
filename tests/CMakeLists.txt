include(GoogleTest)

add_executable(herd_unit_tests
  unit/test_geometry.cpp
  unit/test_formation.cpp
  unit/test_grid_map.cpp
  unit/test_planner.cpp
  unit/test_laws.cpp
  unit/test_sheepdog_controller.cpp
  unit/test_routed.cpp
  unit/test_world_model.cpp
  unit/test_scenario.cpp
  unit/test_fault_plan.cpp
  unit/test_loss_model.cpp
  unit/test_deadline.cpp
  unit/test_topics.cpp
  unit/test_run_files.cpp
  unit/test_checkpoint.cpp
  unit/test_generator.cpp
  unit/test_tick_engine.cpp
  unit/test_registry.cpp
  unit/test_sim_network.cpp
  unit/test_file_io.cpp
)
target_link_libraries(herd_unit_tests PRIVATE herd_core GTest::gmock GTest::gtest_main)
# topics.hpp spells the topic names; it is header-only and includes no DDS header.
target_include_directories(herd_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/common/dds/include)
target_compile_definitions(herd_unit_tests PRIVATE
  HERD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  HERD_TEST_RESOURCES="${CMAKE_CURRENT_SOURCE_DIR}/resources")
gtest_discover_tests(herd_unit_tests DISCOVERY_TIMEOUT 30 PROPERTIES LABELS unit)

add_subdirectory(docs)  # docs/ against the code (label docs)

if(HERD_WITH_DDS)
  add_subdirectory(integration)
  add_subdirectory(protocol)  # the world's responses to a misbehaving agent (herd-rogue-agent)
  add_subdirectory(interop)   # a second DDS vendor (Cyclone DDS) on herd's topics; skipped without it
  add_subdirectory(python)    # the Python SDK (examples/python) in real runs; skipped without the module
  add_subdirectory(security)
  add_subdirectory(dds)      # the DDS glue in one process: nodes, writers, keystore, static endpoints
  add_subdirectory(browser)  # herd view in Chromium, herd export read back (label browser, view)
  add_subdirectory(cli)      # herd_cli_tests: the parts of the herd command (label cli-unit)
  # `herd generate` then `herd check`, and its refusals: the herd binary alone, no DDS traffic.
  add_test(NAME generate_cli
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/generate_test.sh $<TARGET_FILE:herd>
                   ${CMAKE_BINARY_DIR}/test-runs/generate)
  set_tests_properties(generate_cli PROPERTIES LABELS cli TIMEOUT 120)
  # Every process binary's command line: a bad option exits 2 naming it (no DDS traffic).
  add_test(NAME process_flags
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/process_flags_test.sh ${CMAKE_BINARY_DIR}/bin)
  set_tests_properties(process_flags PROPERTIES LABELS cli TIMEOUT 60)
  add_subdirectory(containers)
  # The C++ SDK: installed into a prefix under the build tree, examples/cpp built against it,
  # its sheep as sheep 4 and as sheep 1 of open_field (domains 150-152; alone: they are shared).
  add_test(NAME sdk_example
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sdk/sdk_test.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR} 150)
  set_tests_properties(sdk_example PROPERTIES LABELS "integration;sdk" TIMEOUT 900 RUN_SERIAL TRUE)
endif()

if(HERD_WITH_DDS)
  # The world process's parts on their own (no DDS traffic).
  add_executable(herd_world_tests world/test_world_parts.cpp)
  target_link_libraries(herd_world_tests PRIVATE herd_world GTest::gtest_main)
  gtest_discover_tests(herd_world_tests DISCOVERY_TIMEOUT 30 PROPERTIES LABELS unit)
endif()
