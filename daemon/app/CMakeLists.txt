# SPDX-License-Identifier: Apache-2.0
# torsiond: main, command line, config document, logging, lifecycle (sd_notify, watchdog, signals).
#
# torsiond_config  the typed config document (DaemonConfig + load_daemon_config); the pipeline and
#                  the tests link it. Sub-sections use their owners' parsers when those are built.
# torsiond_app     everything of the daemon but main(), so tests can drive it.
# torsiond         the executable.

add_library(torsiond_config STATIC daemon_config.cpp config_parts.cpp)
add_library(torsiond::config ALIAS torsiond_config)
target_include_directories(torsiond_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(torsiond_config PUBLIC torsion::config nlohmann_json::nlohmann_json PRIVATE torsion_warnings)

# A config section is typed when its owner's library target and header exist in this tree.
function(_torsiond_config_part macro target)
  set(ok TRUE)
  if(NOT TARGET ${target})
    set(ok FALSE)
  endif()
  foreach(header IN LISTS ARGN)
    if(NOT EXISTS ${header})
      set(ok FALSE)
    endif()
  endforeach()
  if(ok)
    target_link_libraries(torsiond_config PUBLIC ${target})
    target_compile_definitions(torsiond_config PUBLIC ${macro}=1)
  else()
    message(STATUS "torsiond: config section ${macro} kept as raw JSON (${target} or its header not built yet)")
  endif()
endfunction()
set(_core ${PROJECT_SOURCE_DIR}/libcore)
_torsiond_config_part(TORSIOND_HAVE_ENCODER_CONFIG torsion_encoder ${_core}/encoder/encoder_config.hpp)
_torsiond_config_part(TORSIOND_HAVE_IO_CONFIG torsion_io ${_core}/io/ring_config.hpp ${_core}/io/window_scheduler.hpp)
_torsiond_config_part(TORSIOND_HAVE_DIAG_CONFIG torsion_diag ${_core}/diag/chain_params.hpp
                      ${_core}/diag/health_monitor.hpp ${_core}/diag/machine_config.hpp)
_torsiond_config_part(TORSIOND_HAVE_DDS_CONFIG torsiond_dds ${PROJECT_SOURCE_DIR}/daemon/dds/dds_config.hpp)

add_library(torsiond_app STATIC cli.cpp logging.cpp notify.cpp signals.cpp parts.cpp plugin_check.cpp lifecycle.cpp)
target_link_libraries(torsiond_app
  PUBLIC torsiond_config spdlog::spdlog CLI11::CLI11 PkgConfig::SYSTEMD Threads::Threads
  PRIVATE torsion_warnings)
set(TORSIOND_DEFAULT_CONFIG ${CMAKE_INSTALL_FULL_SYSCONFDIR}/torsion/torsiond.json)
set(TORSIOND_DEFAULT_CONFIG ${TORSIOND_DEFAULT_CONFIG} PARENT_SCOPE)
target_compile_definitions(torsiond_app PRIVATE
  TORSIOND_VERSION="${PROJECT_VERSION}"
  TORSIOND_DEFAULT_CONFIG="${TORSIOND_DEFAULT_CONFIG}")
if(TARGET torsiond_pipeline AND EXISTS ${PROJECT_SOURCE_DIR}/daemon/pipeline/pipeline.hpp)
  target_link_libraries(torsiond_app PUBLIC torsiond_pipeline)
  target_compile_definitions(torsiond_app PUBLIC TORSIOND_HAVE_PIPELINE=1)
  if(TARGET torsiond_dds AND EXISTS ${PROJECT_SOURCE_DIR}/daemon/dds/publisher.hpp)
    target_link_libraries(torsiond_app PUBLIC torsiond_dds)
    target_compile_definitions(torsiond_app PUBLIC TORSIOND_HAVE_PUBLISHER=1)
  endif()
else()
  message(STATUS "torsiond: no pipeline in this tree yet; torsiond runs its lifecycle with no parts")
endif()

add_executable(torsiond main.cpp)
target_link_libraries(torsiond PRIVATE torsiond_app torsion_warnings)
install(TARGETS torsiond RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
