# SPDX-License-Identifier: Apache-2.0
# Replay source: a recorded signal (the formats torsion-analyze reads) with its JSON sidecar.
torsion_add_source_plugin(replay
  SOURCES replay_source.cpp
  LIBS torsion_source torsion_signal)
