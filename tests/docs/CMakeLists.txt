# The docs test (label docs, no DDS): the reference pages in docs/ against the code. Scenario and
# fault-plan keys come from the loaders' own list (herd/file_keys.hpp), options from each --help.
add_executable(herd_doc_keys doc_keys.cpp)
target_link_libraries(herd_doc_keys PRIVATE herd_core)

find_package(Python3 COMPONENTS Interpreter REQUIRED)
set(HERD_DOC_BINARIES "")
if(HERD_WITH_DDS)
  set(HERD_DOC_BINARIES --herd $<TARGET_FILE:herd> --world $<TARGET_FILE:herd-world>
                        --sheep $<TARGET_FILE:herd-sheep> --sheepdog $<TARGET_FILE:herd-sheepdog>)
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
