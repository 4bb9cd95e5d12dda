# SPDX-License-Identifier: Apache-2.0
add_executable(torsion-trend main.cpp time_arg.cpp output.cpp trend_plot.cpp)
target_link_libraries(torsion-trend PRIVATE torsiond_history torsiond_config torsion_tools_gnuplot CLI11::CLI11
                      torsion_warnings)
install(TARGETS torsion-trend RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
