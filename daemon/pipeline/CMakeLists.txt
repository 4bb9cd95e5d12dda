# SPDX-License-Identifier: Apache-2.0
# The daemon's pipeline: plugin loader, acquisition threads, rings, window scheduling, analysis
# threads, result ring and status counters. Static library linked by torsiond (daemon/app).
# daemon_config_adapter.cpp maps app::DaemonConfig (torsiond_config, defined later in daemon/app;
# CMake resolves the name at generate time).
# The loader alone (dlopen + the C ABI checks), so plugin tests need no analysis code.
add_library(torsiond_plugin_loader STATIC plugin_loader.cpp)
target_include_directories(torsiond_plugin_loader PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(torsiond_plugin_loader
  PUBLIC torsion_source torsion_config nlohmann_json::nlohmann_json
  PRIVATE spdlog::spdlog ${CMAKE_DL_LIBS} torsion_warnings)
# The installed plugins and data as seen from the installed torsiond, so an install moved
# elsewhere (`cmake --install --prefix P`, a relocated package) still finds its own.
file(RELATIVE_PATH _bin_to_plugins ${CMAKE_INSTALL_FULL_BINDIR} ${TORSION_PLUGIN_INSTALL_DIR})
file(RELATIVE_PATH _bin_to_data ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_DATADIR}/torsion)
target_compile_definitions(torsiond_plugin_loader PRIVATE
  TORSION_PLUGIN_REL_TO_BIN="${_bin_to_plugins}"
  TORSION_DATA_REL_TO_BIN="${_bin_to_data}"
  TORSION_PLUGIN_BUILD_DIR="${TORSION_PLUGIN_BUILD_DIR}"
  TORSION_PLUGIN_INSTALL_DIR="${TORSION_PLUGIN_INSTALL_DIR}"
  TORSION_BINARY_DIR="${PROJECT_BINARY_DIR}"
  TORSION_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TORSION_DATA_INSTALL_DIR="${CMAKE_INSTALL_FULL_DATADIR}/torsion")

add_library(torsiond_pipeline STATIC
  acquisition.cpp analysis.cpp baseline_store.cpp diag_analyzer.cpp result_ring.cpp status.cpp
  pipeline.cpp daemon_config_adapter.cpp)
add_library(torsiond::pipeline ALIAS torsiond_pipeline)
target_include_directories(torsiond_pipeline PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(torsiond_pipeline
  PUBLIC torsiond_plugin_loader torsion_source torsion_config torsion_io torsion_encoder torsion_diag torsiond_config
         torsiond_history
         nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE spdlog::spdlog ${CMAKE_DL_LIBS} torsion_warnings)
