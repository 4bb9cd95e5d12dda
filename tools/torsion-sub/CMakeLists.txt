# SPDX-License-Identifier: Apache-2.0
add_executable(torsion-sub main.cpp live_view.cpp stats.cpp stdout_writer.cpp)
target_link_libraries(torsion-sub PRIVATE torsiond_dds CLI11::CLI11 nlohmann_json::nlohmann_json torsion_warnings)
install(TARGETS torsion-sub RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
