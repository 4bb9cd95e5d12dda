# SPDX-License-Identifier: Apache-2.0
# torsion-sim: the virtual gearbox from the shell (docs/model.md, BRIEF.md contract).
add_executable(torsion-sim main.cpp sim_faults.cpp sim_guard.cpp sim_output.cpp sim_run.cpp)
target_link_libraries(torsion-sim PRIVATE torsion::model torsion::encoder CLI11::CLI11 nlohmann_json::nlohmann_json
                      PkgConfig::SNDFILE torsion_warnings)
# Where the shipped gearbox file is found: beside an installed binary, else in this source tree.
target_compile_definitions(torsion-sim PRIVATE
  TORSION_SIM_SOURCE_CONFIG="${PROJECT_SOURCE_DIR}/configs/paper-gearbox.json"
  TORSION_SIM_DATADIR_REL="${CMAKE_INSTALL_DATADIR}/torsion/configs/paper-gearbox.json")
install(TARGETS torsion-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
