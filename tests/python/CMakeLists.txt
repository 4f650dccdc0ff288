# The Python SDK end to end: examples/python agents in real runs through herd run --external.
# Without the module (no pybind11-dev) the tests are still registered and skip saying why.
if(TARGET herd_python)
  set(HERD_PYTHON_MODULE_DIR ${CMAKE_BINARY_DIR}/python)
else()
  set(HERD_PYTHON_MODULE_DIR "")
endif()
add_executable(herd_python_tests test_python_agents.cpp)
target_link_libraries(herd_python_tests PRIVATE herd_test_harness GTest::gtest_main)
target_compile_definitions(herd_python_tests PRIVATE
  HERD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  HERD_PYTHON_MODULE_DIR="${HERD_PYTHON_MODULE_DIR}"
  HERD_PYTHON_EXE="${PYTHON_EXECUTABLE}")
add_dependencies(herd_python_tests herd herd-world herd-sheep herd-sheepdog)
if(TARGET herd_python)
  add_dependencies(herd_python_tests herd_python)
endif()
gtest_discover_tests(herd_python_tests DISCOVERY_TIMEOUT 30
                     PROPERTIES TIMEOUT 300 LABELS "python;integration" SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
