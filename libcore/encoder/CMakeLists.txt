# SPDX-License-Identifier: Apache-2.0
# Virtual encoder and counter card, IAS from tick counts (eq. 40), eq. 41 check, resampling.
torsion_core_module(encoder encoder_config.cpp virtual_encoder.cpp ias_from_ticks.cpp resample.cpp)
target_link_libraries(torsion_encoder PUBLIC torsion_config)
