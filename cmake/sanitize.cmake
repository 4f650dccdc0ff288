# Sanitizer builds: -DHERD_SANITIZE=address,undefined (ASan and UBSan together) or thread (TSan)
# compiles and links every herd target with -fsanitize=... and frame pointers, for readable
# stacks. Fast DDS, spdlog and the other system libraries stay uninstrumented: ASan and UBSan see
# herd's own memory, TSan herd's own accesses (and every lock, since it intercepts pthreads).
# scripts/sanitize.sh configures, builds and runs the labels that pass clean this way.
set(HERD_SANITIZE "" CACHE STRING "Sanitizers for every herd target: address, undefined, address,undefined or thread (empty: none)")
if(HERD_SANITIZE)
  string(REPLACE "," ";" herd_sanitizers "${HERD_SANITIZE}")
  foreach(s IN LISTS herd_sanitizers)
    if(NOT s MATCHES "^(address|undefined|thread)$")
      message(FATAL_ERROR "HERD_SANITIZE: '${s}' is not address, undefined or thread")
    endif()
  endforeach()
  if("thread" IN_LIST herd_sanitizers AND "address" IN_LIST herd_sanitizers)
    message(FATAL_ERROR "HERD_SANITIZE: thread and address cannot be combined (two builds)")
  endif()
  add_compile_options(-fsanitize=${HERD_SANITIZE} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${HERD_SANITIZE})
  message(STATUS "herd: sanitizers ${HERD_SANITIZE}")
endif()
