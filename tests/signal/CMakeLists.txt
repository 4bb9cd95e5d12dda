# SPDX-License-Identifier: Apache-2.0
torsion_add_gtest(test_signal SOURCES test_signal.cpp
                  LIBS torsion::signal nlohmann_json::nlohmann_json PkgConfig::SNDFILE PkgConfig::MATIO)
