# SPDX-License-Identifier: Apache-2.0
torsion_core_module(model kinematics.cpp)
