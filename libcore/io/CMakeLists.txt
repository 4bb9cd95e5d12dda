# SPDX-License-Identifier: Apache-2.0
# Sample types, SPSC ring, window scheduler, CAN wire format, counter-card records.
torsion_core_module(io ring_config.cpp window_scheduler.cpp can_mapping.cpp can_decoder.cpp can_encoder.cpp
                    counter_record.cpp ticks_to_ias.cpp)
target_link_libraries(torsion_io PUBLIC torsion_config torsion_encoder)
