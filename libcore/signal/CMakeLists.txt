# SPDX-License-Identifier: Apache-2.0
# Owned by the signal part: torsion_core_module(signal <sources>) and its PUBLIC dependencies.
torsion_core_module(signal signal_meta.cpp signal_reader.cpp sndfile_errors.cpp mat_reader.cpp)
target_link_libraries(torsion_signal PUBLIC torsion_config torsion_diag PRIVATE PkgConfig::SNDFILE PkgConfig::MATIO ZLIB::ZLIB)
