# The docs test (label docs, no DDS): the reference pages in docs/ against the code. Scenario and
# fault-plan keys come from the loaders' own list (herd/file_keys.hpp), options from each --help
# and each script's own parser, environment variables from the sources.
add_executable(herd_doc_keys doc_keys.cpp)
target_link_libraries(herd_doc_keys PRIVATE herd_core)

find_package(Python3 COMPONENTS Interpreter REQUIRED)
set(HERD_DOC_BINARIES "")
if(HERD_WITH_DDS)
  set(HERD_DOC_BINARIES --herd $<TARGET_FILE:herd> --world $<TARGET_FILE:herd-world>
                        --sheep $<TARGET_FILE:herd-sheep> --sheepdog $<TARGET_FILE:herd-sheepdog>
                        --static-endpoints $<TARGET_FILE:herd-static-endpoints>)
endif()
add_test(NAME docs_reference
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_docs.py
                 --root ${PROJECT_SOURCE_DIR} --keys $<TARGET_FILE:herd_doc_keys> ${HERD_DOC_BINARIES})
set_tests_properties(docs_reference PROPERTIES LABELS docs TIMEOUT 60)

# Every function of the processes' libraries (world/, herd/) stays under 80 lines, signature to
# closing brace; the script checks its own parser on a sample first.
add_test(NAME function_lengths
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/function_lengths.py --self-test --max 80
                 ${PROJECT_SOURCE_DIR}/world ${PROJECT_SOURCE_DIR}/herd)
set_tests_properties(function_lengths PROPERTIES LABELS docs TIMEOUT 60)

# summary.json's and plan.json's keys from two real runs of open_field (in-process, and over DDS
# on domain 187) against docs/outputs.md, both ways; herd plan against plan.json.
if(HERD_WITH_DDS)
  add_test(NAME docs_summary_keys
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_summary_keys.py
                   --root ${PROJECT_SOURCE_DIR} --herd $<TARGET_FILE:herd> --domain 187
                   --out ${CMAKE_CURRENT_BINARY_DIR}/summary_keys)
  set_tests_properties(docs_summary_keys PROPERTIES LABELS docs TIMEOUT 240)
endif()
