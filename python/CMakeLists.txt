# The `herd` Python module (pybind11): an agent written in Python joins a run through the same
# AgentSession as herd-sheep. Built into build/python/herd/ (PYTHONPATH=build/python).
# The module is a shared object: the static libraries it links are position-independent code
# (CMakeLists.txt builds every library so).

set(HERD_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/herd)
pybind11_add_module(herd_python MODULE module.cpp py_scenario.cpp py_agent.cpp)
set_target_properties(herd_python PROPERTIES OUTPUT_NAME _herd LIBRARY_OUTPUT_DIRECTORY ${HERD_PYTHON_DIR})
target_link_libraries(herd_python PRIVATE herd_dds)

# The pure-Python part of the package, beside the extension; it finds the QoS profiles at
# build/share/herd (configured by common/dds) unless HERD_PROFILES says otherwise.
configure_file(herd/__init__.py ${HERD_PYTHON_DIR}/__init__.py COPYONLY)
