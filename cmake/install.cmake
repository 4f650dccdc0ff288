# The C++ SDK's install: `cmake --install build --prefix P` puts the headers, the libraries
# (herd_core, herd_msgs, herd_dds, herd_agent), the IDL, the QoS profiles and a CMake package
# in P, so that a project of its own says find_package(herd) and links herd::agent.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

install(TARGETS herd_core herd_msgs herd_dds herd_agent EXPORT herdTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} ${CMAKE_INSTALL_INCLUDEDIR}/herd_msgs)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/common/include/herd ${PROJECT_SOURCE_DIR}/common/dds/include/herd
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${CMAKE_BINARY_DIR}/generated/herd_msgs/herd.h ${CMAKE_BINARY_DIR}/generated/herd_msgs/herdPubSubTypes.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/herd_msgs)
install(FILES ${PROJECT_SOURCE_DIR}/idl/herd.idl DESTINATION ${CMAKE_INSTALL_DATADIR}/herd/idl)
# An agent looks for the profiles at <its dir>/../share/herd/ (or $HERD_PROFILES): an agent
# installed into P/bin finds them here.
install(FILES ${PROJECT_SOURCE_DIR}/config/herd_profiles.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/herd)

set(HERD_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/herd)
install(EXPORT herdTargets NAMESPACE herd:: DESTINATION ${HERD_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/herdConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/cmake/herdConfig.cmake INSTALL_DESTINATION ${HERD_CMAKE_DIR}
                              PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/cmake/herdConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_BINARY_DIR}/cmake/herdConfig.cmake ${CMAKE_BINARY_DIR}/cmake/herdConfigVersion.cmake
        DESTINATION ${HERD_CMAKE_DIR})
