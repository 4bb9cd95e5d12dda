# SPDX-License-Identifier: Apache-2.0
torsion_add_gtest(test_signal SOURCES test_signal.cpp
                  LIBS torsion::signal nlohmann_json::nlohmann_json PkgConfig::SNDFILE PkgConfig::MATIO)
# ReadOptions::max_samples against compressible files (FLAC of silence, zlib .mat).
torsion_add_gtest(test_signal_limits SOURCES test_signal_limits.cpp
                  LIBS torsion::signal PkgConfig::SNDFILE PkgConfig::MATIO)
# Messages for bad signal files (issue 13, item 6).
torsion_add_gtest(test_signal_messages SOURCES test_signal_messages.cpp
                  LIBS torsion::signal PkgConfig::MATIO ZLIB::ZLIB)
