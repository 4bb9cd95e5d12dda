# SPDX-License-Identifier: Apache-2.0
# torsiond: the config document, the command line and the service lifecycle (docs/operations.md).
torsion_add_gtest(test_daemon_config SOURCES test_daemon_config.cpp LIBS torsiond_config LABELS daemon)
torsion_add_gtest(test_daemon_units SOURCES test_progress_watchdog.cpp test_logging.cpp test_drop_watch.cpp LIBS torsiond_app
  LABELS daemon)

add_library(torsiond_test_process STATIC process.cpp)
target_link_libraries(torsiond_test_process PRIVATE torsion_warnings)

foreach(t torsiond_cli torsiond_lifecycle)
  torsion_add_gtest(test_${t} SOURCES test_${t}.cpp
                    LIBS torsiond_test_process nlohmann_json::nlohmann_json
                    LABELS daemon TIMEOUT 120)
  target_compile_definitions(test_${t} PRIVATE TORSIOND_PATH="$<TARGET_FILE:torsiond>"
                                               TORSION_VERSION="${PROJECT_VERSION}")
  add_dependencies(test_${t} torsiond torsion-source-simulator)  # the shipped config's source
endforeach()

torsion_add_gtest(test_baseline_store SOURCES test_baseline_store.cpp LIBS torsiond_app LABELS daemon)

# What the watchdog covers: a silent source keeps the pings going, a hung plugin call stops them.
torsion_add_gtest(test_torsiond_watchdog SOURCES test_torsiond_watchdog.cpp
                  LIBS torsiond_test_process nlohmann_json::nlohmann_json
                  LABELS daemon TIMEOUT 120)
target_compile_definitions(test_torsiond_watchdog PRIVATE TORSIOND_PATH="$<TARGET_FILE:torsiond>"
                           TORSION_TEST_PLUGIN_DIR="${PROJECT_BINARY_DIR}/tests/plugins/modules")
add_dependencies(test_torsiond_watchdog torsiond torsion-source-test_stall)
