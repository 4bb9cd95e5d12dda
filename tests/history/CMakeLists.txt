# SPDX-License-Identifier: Apache-2.0
# The trend history (docs/history.md): writer, reader, aging, kill -9 recovery, torsion-trend, and
# torsiond end to end.
set(_history_test_includes ${PROJECT_SOURCE_DIR}/tests/daemon)

torsion_add_gtest(test_history SOURCES test_history_writer.cpp test_history_aging.cpp test_history_config.cpp
                  LIBS torsiond_history torsiond_config torsiond_test_process SQLite::SQLite3 LABELS history)
target_include_directories(test_history PRIVATE ${_history_test_includes})

add_executable(history_crash_writer crash_writer.cpp)
target_link_libraries(history_crash_writer PRIVATE torsiond_history torsion_warnings)
torsion_add_gtest(test_history_crash SOURCES test_history_crash.cpp
                  LIBS torsiond_history torsiond_test_process SQLite::SQLite3 LABELS history TIMEOUT 120)
target_include_directories(test_history_crash PRIVATE ${_history_test_includes})
target_compile_definitions(test_history_crash PRIVATE HISTORY_CRASH_WRITER="$<TARGET_FILE:history_crash_writer>")
add_dependencies(test_history_crash history_crash_writer)

torsion_add_gtest(test_torsion_trend SOURCES test_torsion_trend.cpp
                  LIBS torsiond_history torsiond_test_process nlohmann_json::nlohmann_json SQLite::SQLite3
                  LABELS history TIMEOUT 120)
target_include_directories(test_torsion_trend PRIVATE ${_history_test_includes})
target_compile_definitions(test_torsion_trend PRIVATE TORSION_TREND_PATH="$<TARGET_FILE:torsion-trend>")
add_dependencies(test_torsion_trend torsion-trend)

torsion_add_gtest(test_history_daemon SOURCES test_history_daemon.cpp
                  LIBS torsiond_history torsiond_test_process nlohmann_json::nlohmann_json SQLite::SQLite3
                  LABELS "history;daemon" TIMEOUT 180)
target_include_directories(test_history_daemon PRIVATE ${_history_test_includes})
target_compile_definitions(test_history_daemon PRIVATE TORSIOND_PATH="$<TARGET_FILE:torsiond>"
                                                       TORSION_TREND_PATH="$<TARGET_FILE:torsion-trend>")
add_dependencies(test_history_daemon torsiond torsion-trend torsion-source-simulator)
