# SPDX-License-Identifier: Apache-2.0
# Counter-card source: tick-count records (docs/counter-card-format.md) from a character device,
# a FIFO, or a recorded count file.
torsion_add_source_plugin(counter_card
  SOURCES counter_card_source.cpp
  LIBS torsion_source torsion_io)
