# SPDX-License-Identifier: Apache-2.0
# The virtual gearbox as a source: libtorsion-source-simulator.so (built and installed by default).
torsion_add_source_plugin(simulator
  SOURCES simulator_source.cpp simulator_options.cpp can_output.cpp
  LIBS torsion_source torsion_model torsion_encoder torsion_io torsion_socketcan Threads::Threads)
