# SPDX-License-Identifier: Apache-2.0
torsion_add_gtest(test_diag_families SOURCES test_families.cpp LIBS torsion::diag)
torsion_add_gtest(test_diag_chain SOURCES test_chain.cpp LIBS torsion::diag TIMEOUT 600)
torsion_add_gtest(test_diag_monitor_config SOURCES test_monitor_config.cpp LIBS torsion::diag)
torsion_add_gtest(test_diag_reference_data SOURCES test_reference_data.cpp LIBS torsion::diag torsion::signal
                  nlohmann_json::nlohmann_json LABELS shared_data TIMEOUT 900)
torsion_add_gtest(test_diag_analyze_cli SOURCES test_analyze_cli.cpp LIBS torsion::signal nlohmann_json::nlohmann_json
                  TIMEOUT 600)
add_dependencies(test_diag_analyze_cli torsion-analyze)
target_compile_definitions(test_diag_analyze_cli PRIVATE TORSION_ANALYZE_EXE="$<TARGET_FILE:torsion-analyze>")
torsion_add_gtest(test_diag_gearbox_cases SOURCES test_gearbox_cases.cpp LIBS torsion::diag torsion::encoder TIMEOUT 900)
torsion_add_gtest(test_diag_operating_states SOURCES test_operating_states.cpp LIBS torsion::diag)
# torsion-analyze's peak memory on a compressible FLAC, and a FIFO as the signal (issue 13).
torsion_add_gtest(test_diag_analyze_resources SOURCES test_analyze_resources.cpp LIBS PkgConfig::SNDFILE TIMEOUT 300)
add_dependencies(test_diag_analyze_resources torsion-analyze)
target_compile_definitions(test_diag_analyze_resources PRIVATE TORSION_ANALYZE_EXE="$<TARGET_FILE:torsion-analyze>")
