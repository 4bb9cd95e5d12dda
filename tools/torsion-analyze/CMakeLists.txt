# SPDX-License-Identifier: Apache-2.0
add_executable(torsion-analyze main.cpp report.cpp plot.cpp bench.cpp baseline.cpp)
target_link_libraries(torsion-analyze PRIVATE torsion::diag torsion::signal nlohmann_json::nlohmann_json
                      CLI11::CLI11 torsion_tools_gnuplot torsion_warnings)
install(TARGETS torsion-analyze RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
