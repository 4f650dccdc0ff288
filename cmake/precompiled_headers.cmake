# Precompiled headers: the third-party headers most files include (Eigen, nlohmann/json, and for
# the DDS side Fast DDS and spdlog) take each file 1-3 s to parse, as long as many of our files
# take to compile. They are parsed once: one header for herd_core (no DDS) and one for herd_dds,
# which every DDS library reuses. A precompiled header serves only files compiled with the same
# flags: the libraries share theirs (all position-independent); an executable's main file (PIE)
# and the tests go without.
# -DHERD_PRECOMPILED_HEADERS=OFF turns them off, e.g. to check that each file includes what it uses.
option(HERD_PRECOMPILED_HEADERS "Parse the common third-party headers once (precompiled headers)" ON)

set(HERD_PCH_CORE <Eigen/Core> <nlohmann/json.hpp> <map> <memory> <optional> <string> <vector>)
set(HERD_PCH_DDS ${HERD_PCH_CORE}
  <fastdds/dds/domain/DomainParticipant.hpp> <fastdds/dds/domain/DomainParticipantListener.hpp>
  <fastdds/dds/publisher/DataWriter.hpp> <fastdds/dds/publisher/DataWriterListener.hpp>
  <fastdds/dds/subscriber/DataReader.hpp> <fastdds/dds/subscriber/DataReaderListener.hpp>
  <fastdds/dds/subscriber/SampleInfo.hpp> <fastdds/dds/topic/TypeSupport.hpp>
  "${PROJECT_SOURCE_DIR}/common/dds/include/herd/dds/log.hpp")

# herd_precompiled_headers(<core|dds> TARGET...): `core` gives each target herd_core's header,
# `dds` herd_dds's (herd_dds itself first, then libraries that link it).
function(herd_precompiled_headers kind)
  if(NOT HERD_PRECOMPILED_HEADERS)
    return()
  endif()
  set(owner herd_${kind})
  foreach(target IN LISTS ARGN)
    if(target STREQUAL owner)
      string(TOUPPER "${kind}" upper)
      target_precompile_headers(${target} PRIVATE ${HERD_PCH_${upper}})
    else()
      target_precompile_headers(${target} REUSE_FROM ${owner})
    endif()
  endforeach()
endfunction()
