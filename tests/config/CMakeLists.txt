# SPDX-License-Identifier: Apache-2.0
torsion_add_gtest(test_json_reader SOURCES test_json_reader.cpp LIBS torsion::config)
