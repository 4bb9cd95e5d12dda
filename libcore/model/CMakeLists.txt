# SPDX-License-Identifier: Apache-2.0
torsion_core_module(model
  kinematics.cpp
  gearbox_config.cpp
  fault_schedule.cpp
  hertz.cpp
  mesh.cpp
  planetary_model.cpp
  steady_state.cpp
  gearbox_simulator.cpp)
target_link_libraries(torsion_model PUBLIC torsion::config PRIVATE Eigen3::Eigen)
# The right-hand side is the hot loop of the simulator (bench/model): -O3 measured ~10 % faster.
set_source_files_properties(planetary_model.cpp PROPERTIES COMPILE_OPTIONS "-O3")
