# SPDX-License-Identifier: Apache-2.0
# The offline tools as a user chains them: torsion-sim writes a signal and its sidecar,
# torsion-analyze reads both.
torsion_add_gtest(test_tools_sim_analyze SOURCES test_sim_analyze.cpp LIBS torsion::signal nlohmann_json::nlohmann_json
                  TIMEOUT 600)
add_dependencies(test_tools_sim_analyze torsion-sim torsion-analyze)
target_compile_definitions(test_tools_sim_analyze PRIVATE
  TORSION_SIM_EXE="$<TARGET_FILE:torsion-sim>" TORSION_ANALYZE_EXE="$<TARGET_FILE:torsion-analyze>")

# torsion-sim's fault schedule alone (--fault-onset-s, --growth-mm-per-h, --faults FILE).
torsion_add_gtest(test_tools_sim_schedule SOURCES test_sim_schedule.cpp LIBS nlohmann_json::nlohmann_json
                  TIMEOUT 300)
add_dependencies(test_tools_sim_schedule torsion-sim)
target_compile_definitions(test_tools_sim_schedule PRIVATE TORSION_SIM_EXE="$<TARGET_FILE:torsion-sim>")

# torsion-sub's terminal view, built from the tool's own source.
torsion_add_gtest(test_tools_live_view SOURCES test_live_view.cpp ${PROJECT_SOURCE_DIR}/tools/torsion-sub/live_view.cpp
                  LIBS nlohmann_json::nlohmann_json)
target_include_directories(test_tools_live_view PRIVATE ${PROJECT_SOURCE_DIR}/tools/torsion-sub)

# torsion-sim's free-space check and clean stop on SIGINT/SIGTERM (issue 13, item 5c).
torsion_add_gtest(test_tools_sim_guards SOURCES test_sim_guards.cpp LIBS torsion::signal nlohmann_json::nlohmann_json
                  LABELS tools TIMEOUT 300)
add_dependencies(test_tools_sim_guards torsion-sim)
target_compile_definitions(test_tools_sim_guards PRIVATE TORSION_SIM_EXE="$<TARGET_FILE:torsion-sim>")
