# herd_dds: the DDS glue every herd process shares (participant from the XML profiles, typed
# writers and readers, topic names, process plumbing: logging, domain, signals).
add_library(herd_dds STATIC
  src/node.cpp
  src/process.cpp
  src/convert.cpp
  src/agent_session.cpp
  src/fault_transport.cpp
  src/discovery_server.cpp
  src/grants.cpp
  src/keystore.cpp
  src/security.cpp
  src/static_endpoints.cpp
)
# DDS Security: certificates and signed documents made and checked with OpenSSL (libcrypto),
# the library Fast DDS's own security plugins use.
find_package(OpenSSL 3 REQUIRED)
target_include_directories(herd_dds PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                           $<INSTALL_INTERFACE:include>)
set_target_properties(herd_dds PROPERTIES EXPORT_NAME dds)
target_link_libraries(herd_dds PUBLIC herd_core herd_msgs fastrtps fastcdr spdlog::spdlog CLI11::CLI11 OpenSSL::Crypto)

# herd_agent: the C++ SDK (herd/agent.hpp): run_sheep and run_sheepdog, the entry points of
# herd-sheep and herd-sheepdog and of a user's own agents.
add_library(herd_agent STATIC src/agent_cli.cpp src/agent_sheep.cpp src/agent_sheepdog.cpp)
target_link_libraries(herd_agent PUBLIC herd_dds)
set_target_properties(herd_agent PROPERTIES EXPORT_NAME agent)

# The profiles file travels beside the binaries: build/share/herd/herd_profiles.xml.
configure_file(${PROJECT_SOURCE_DIR}/config/herd_profiles.xml
               ${CMAKE_BINARY_DIR}/share/herd/herd_profiles.xml COPYONLY)

# herd-static-endpoints: the static endpoint file of a run, for processes started with
# --discovery static (docs/static-discovery.md).
add_executable(herd-static-endpoints tools/static_endpoints_main.cpp)
target_link_libraries(herd-static-endpoints PRIVATE herd_dds)
