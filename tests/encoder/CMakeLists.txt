# SPDX-License-Identifier: Apache-2.0
torsion_add_gtest(test_encoder
  SOURCES test_encoder_config.cpp test_virtual_encoder.cpp test_ias_edges.cpp test_resample.cpp
  LIBS torsion::encoder)
