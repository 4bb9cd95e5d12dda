# SPDX-License-Identifier: Apache-2.0
add_executable(torsion-canplay main.cpp stream_sources.cpp)
target_include_directories(torsion-canplay PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(torsion-canplay PRIVATE
  torsion_socketcan torsion_io torsion_encoder torsion_model torsion_config
  CLI11::CLI11 nlohmann_json::nlohmann_json torsion_warnings)
install(TARGETS torsion-canplay RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
