# SPDX-License-Identifier: Apache-2.0
# Owned by the diag part: torsion_core_module(diag <sources>) and its PUBLIC dependencies.
torsion_core_module(diag
  machine_config.cpp chain_params.cpp window_result.cpp families.cpp classifier.cpp chain.cpp
  health_monitor.cpp operating_state.cpp alarm_levels.cpp synthetic_signal.cpp)
target_link_libraries(torsion_diag PUBLIC torsion_config torsion_model torsion_dsp)
