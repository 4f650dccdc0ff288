# Interop tests: a Cyclone DDS client (cyclone_tap, C) on the topics of real herd runs (Fast DDS).
# Without Cyclone DDS (its CMake package, idlc) or cJSON the tests are still built and registered,
# and skip saying what is missing: never passed.
find_package(CycloneDDS QUIET)
find_program(HERD_IDLC idlc)
find_package(cJSON QUIET)

set(HERD_CYCLONE_MISSING "")
if(NOT CycloneDDS_FOUND)
  set(HERD_CYCLONE_MISSING "Cyclone DDS was not found (Debian: cyclonedds-dev)")
elseif(NOT HERD_IDLC)
  set(HERD_CYCLONE_MISSING "Cyclone DDS's idlc was not found (Debian: cyclonedds-tools)")
elseif(NOT cJSON_FOUND)
  set(HERD_CYCLONE_MISSING "cJSON was not found (Debian: libcjson-dev)")
endif()

if(HERD_CYCLONE_MISSING STREQUAL "")
  enable_language(C)
  # idl/herd.idl unchanged: Cyclone's C types of the same IDL, so type names match Fast DDS's.
  # Final, as Fast DDS 2.9 serialises them (plain CDR); pinned because idlc means to make
  # appendable its default.
  idlc_generate(TARGET herd_cyclone_msgs FILES ${PROJECT_SOURCE_DIR}/idl/herd.idl DEFAULT_EXTENSIBILITY final)
  add_executable(cyclone_tap cyclone_tap.c)
  set_target_properties(cyclone_tap PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)
  target_link_libraries(cyclone_tap PRIVATE herd_cyclone_msgs CycloneDDS::ddsc cjson)
  set(HERD_CYCLONE_TAP $<TARGET_FILE:cyclone_tap>)
  # cyclone_sheep: a sheep of another vendor, written from docs/protocol.md; it reads the
  # scenario text with libyaml (Debian: libyaml-dev).
  find_path(HERD_LIBYAML_INCLUDE yaml.h)
  find_library(HERD_LIBYAML yaml)
  if(HERD_LIBYAML AND HERD_LIBYAML_INCLUDE)
    add_executable(cyclone_sheep cyclone_sheep.c cyclone_sheep_law.c cyclone_sheep_yaml.c)
    set_target_properties(cyclone_sheep PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)
    target_include_directories(cyclone_sheep PRIVATE ${HERD_LIBYAML_INCLUDE})
    target_link_libraries(cyclone_sheep PRIVATE herd_cyclone_msgs CycloneDDS::ddsc ${HERD_LIBYAML} m)
    set(HERD_CYCLONE_SHEEP $<TARGET_FILE:cyclone_sheep>)
  endif()
  message(STATUS "interop: Cyclone DDS ${CycloneDDS_VERSION} found, building cyclone_tap")
else()
  set(HERD_CYCLONE_TAP "")
  set(HERD_CYCLONE_SHEEP "")
  message(STATUS "interop: ${HERD_CYCLONE_MISSING}; the interop tests will skip")
endif()

add_executable(herd_interop_tests test_cyclone.cpp test_cyclone_sheep.cpp)
target_link_libraries(herd_interop_tests PRIVATE herd_test_harness GTest::gtest_main)
# topics.hpp spells the topic names; it is header-only and includes no DDS header.
target_include_directories(herd_interop_tests PRIVATE ${PROJECT_SOURCE_DIR}/common/dds/include ${PROJECT_SOURCE_DIR}/common/include)
target_compile_definitions(herd_interop_tests PRIVATE
  HERD_CYCLONE_TAP="${HERD_CYCLONE_TAP}"
  HERD_CYCLONE_SHEEP="${HERD_CYCLONE_SHEEP}"
  HERD_CYCLONE_MISSING="${HERD_CYCLONE_MISSING}")
add_dependencies(herd_interop_tests herd herd-world herd-sheep herd-sheepdog)
if(TARGET cyclone_tap)
  add_dependencies(herd_interop_tests cyclone_tap)
endif()
if(TARGET cyclone_sheep)
  add_dependencies(herd_interop_tests cyclone_sheep)
endif()
gtest_discover_tests(herd_interop_tests DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 300 LABELS interop)
