# SPDX-License-Identifier: Apache-2.0
torsion_add_gtest(test_kinematics SOURCES test_kinematics.cpp LIBS torsion::model)
