# SPDX-License-Identifier: Apache-2.0
# torsiond: main, command line, config document, logging, lifecycle (sd_notify, watchdog, signals).
#
# torsiond_config  the typed config document (DaemonConfig + load_daemon_config); the pipeline and
#                  the tests link it. Sub-sections are parsed by their owners' parsers.
# torsiond_app     everything of the daemon but main(), so tests can drive it.
# torsiond         the executable.

add_library(torsiond_config STATIC daemon_config.cpp)
add_library(torsiond::config ALIAS torsiond_config)
target_include_directories(torsiond_config PUBLIC ${PROJECT_SOURCE_DIR})
# The sections other parts own are parsed by their parsers (daemon_config.hpp).
target_link_libraries(torsiond_config
  PUBLIC torsion::config torsion_encoder torsion_io torsion_diag torsiond_dds torsiond_history_config
         nlohmann_json::nlohmann_json
  PRIVATE torsion_warnings)

add_library(torsiond_app STATIC cli.cpp logging.cpp notify.cpp signals.cpp parts.cpp plugin_check.cpp lifecycle.cpp
            state_dir.cpp instance_guard.cpp drop_watch.cpp)
target_link_libraries(torsiond_app
  PUBLIC torsiond_config torsiond_pipeline torsiond_dds spdlog::spdlog CLI11::CLI11 PkgConfig::SYSTEMD Threads::Threads
  PRIVATE torsion_warnings)
set(TORSIOND_DEFAULT_CONFIG ${CMAKE_INSTALL_FULL_SYSCONFDIR}/torsion/torsiond.json)
set(TORSIOND_DEFAULT_CONFIG ${TORSIOND_DEFAULT_CONFIG} PARENT_SCOPE)
target_compile_definitions(torsiond_app PRIVATE
  TORSIOND_VERSION="${PROJECT_VERSION}"
  TORSIOND_DEFAULT_CONFIG="${TORSIOND_DEFAULT_CONFIG}")

add_executable(torsiond main.cpp)
target_link_libraries(torsiond PRIVATE torsiond_app torsion_warnings)
install(TARGETS torsiond RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
