# SPDX-License-Identifier: Apache-2.0
torsion_add_gtest(test_kinematics SOURCES test_kinematics.cpp LIBS torsion::model)
torsion_add_gtest(test_gearbox_config SOURCES test_gearbox_config.cpp LIBS torsion::model)
torsion_add_gtest(test_model_parts SOURCES test_model_parts.cpp LIBS torsion::model)
torsion_add_gtest(test_gearbox_simulator SOURCES test_gearbox_simulator.cpp
                  LIBS torsion::model PkgConfig::FFTW3 TIMEOUT 300)
torsion_add_gtest(test_model_faults SOURCES test_model_faults.cpp
                  LIBS torsion::model PkgConfig::FFTW3 TIMEOUT 300)
torsion_add_gtest(test_model_encoder SOURCES test_model_encoder.cpp LIBS torsion::model torsion::encoder)
torsion_add_gtest(test_healthy_bpfi_lines SOURCES test_healthy_bpfi_lines.cpp
                  LIBS torsion::model PkgConfig::FFTW3 TIMEOUT 300)
torsion_add_gtest(test_fault_schedule SOURCES test_fault_schedule.cpp
                  LIBS torsion::model PkgConfig::FFTW3 TIMEOUT 300)
