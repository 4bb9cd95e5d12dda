# SPDX-License-Identifier: Apache-2.0
# DDS publishing: IDL types (generated into the build tree), the RAII wrapper over Cyclone's C
# API, the daemon config section and the Publisher thread.
set(_idl_names common fault_indicators order_spectrum status alarm)
set(_idl_files "")
set(_idl_outputs "")
foreach(n IN LISTS _idl_names)
  list(APPEND _idl_files ${CMAKE_CURRENT_SOURCE_DIR}/idl/torsion/${n}.idl)
  list(APPEND _idl_outputs ${CMAKE_CURRENT_BINARY_DIR}/torsion/${n}.c ${CMAKE_CURRENT_BINARY_DIR}/torsion/${n}.h)
endforeach()
idlc_generate(TARGET torsion_topics_idl
              FILES ${_idl_files}
              BASE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/idl
              INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/idl/torsion
              WARNINGS no-implicit-extensibility)

# idlc exits 0 even when a generator fails to load: verify the output before compiling it.
set(_idl_stamp ${CMAKE_CURRENT_BINARY_DIR}/torsion/idlc-output-checked.stamp)
add_custom_command(
  OUTPUT ${_idl_stamp}
  COMMAND ${CMAKE_COMMAND} -DDIR=${CMAKE_CURRENT_BINARY_DIR}/torsion "-DNAMES=${_idl_names}"
          "-DTYPES=torsion_topics_FaultIndicators;torsion_topics_OrderSpectrum;torsion_topics_Status;torsion_topics_Alarm"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_idlc_output.cmake
  COMMAND ${CMAKE_COMMAND} -E touch ${_idl_stamp}
  DEPENDS ${_idl_outputs} ${CMAKE_CURRENT_SOURCE_DIR}/check_idlc_output.cmake
  COMMENT "Checking idlc output"
  VERBATIM)
add_custom_target(torsion_topics_idl_check DEPENDS ${_idl_stamp})
add_dependencies(torsion_topics_idl_check torsion_topics_idl_generate)

# The generated C code, compiled once (not with the project's warning flags: it is not ours).
add_library(torsiond_dds_topics STATIC)
target_link_libraries(torsiond_dds_topics PRIVATE torsion_topics_idl)
target_include_directories(torsiond_dds_topics PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(torsiond_dds_topics PUBLIC CycloneDDS::ddsc)
add_dependencies(torsiond_dds_topics torsion_topics_idl_check)

# The publisher maps the pipeline's records (daemon/pipeline headers, diag::WindowResult); it
# needs their headers only, never their libraries (start(Pipeline&) is a template instantiated by
# the daemon, which links the pipeline).
add_library(torsiond_dds STATIC dds_config.cpp profile_check.cpp entity.cpp topics.cpp json_codec.cpp mapping.cpp
  publisher.cpp)
# Debian ships the DDS Security plugins in libddsc0debian/ beside libddsc, in its multiarch folder.
get_target_property(_ddsc_lib CycloneDDS::ddsc LOCATION)
get_filename_component(_ddsc_dir "${_ddsc_lib}" DIRECTORY)
set(TORSION_DDS_SECURITY_PLUGIN_DIR "${_ddsc_dir}/libddsc0debian" CACHE PATH
    "Default folder of libdds_security_{auth,ac,crypto}.so")
target_compile_definitions(torsiond_dds PRIVATE TORSION_DDS_SECURITY_PLUGIN_DIR="${TORSION_DDS_SECURITY_PLUGIN_DIR}")
add_library(torsiond::dds ALIAS torsiond_dds)
target_include_directories(torsiond_dds PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(torsiond_dds
  PUBLIC torsiond_dds_topics torsion::config CycloneDDS::ddsc nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE torsion_warnings)
