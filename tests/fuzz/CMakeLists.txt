# SPDX-License-Identifier: Apache-2.0
# Fuzzing of the config, signal-file and DDS profile parsers (the CAN and counter-card fuzzers
# live in tests/io/fuzz). scripts/fuzz builds and runs every libFuzzer target against the seed
# corpus in corpus/ and replays regressions/ (docs/fuzzing.md). Two halves, as there:
# - mutation gtests, built by every compiler (the gcc build's fuzzing): thousands of structured
#   mutations of configs/torsiond.json, of signal sidecars, and of small valid WAV/AIFF/FLAC/CSV/
#   MAT/raw files, checking that only the documented exceptions come out and that every config
#   problem's JSON pointer leads into the document;
# - libFuzzer targets, clang only. For coverage-guided runs configure the libraries with the
#   fuzzer's instrumentation too, e.g.
#     CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz-clang -DTORSION_SANITIZE=address,undefined \
#       -DCMAKE_CXX_FLAGS=-fsanitize=fuzzer-no-link -DCMAKE_C_FLAGS=-fsanitize=fuzzer-no-link
#     build-fuzz-clang/tests/fuzz/fuzz_config_document -max_total_time=60 configs/
#     build-fuzz-clang/tests/fuzz/fuzz_signal_meta -max_total_time=60 tests/data/
#     build-fuzz-clang/tests/fuzz/fuzz_signal_file -max_total_time=60 -max_len=4096
#   fuzz_dds_profile checks profiles and the security fragment only: it never creates a domain.

set(_fuzz_config_libs torsiond_config torsion::config nlohmann_json::nlohmann_json)
set(_fuzz_signal_libs torsion::signal torsion::config nlohmann_json::nlohmann_json)

torsion_add_gtest(test_fuzz_config SOURCES test_config_mutation.cpp LIBS ${_fuzz_config_libs} TIMEOUT 120)
torsion_add_gtest(test_fuzz_signal SOURCES test_signal_mutation.cpp
                  LIBS ${_fuzz_signal_libs} PkgConfig::SNDFILE PkgConfig::MATIO TIMEOUT 120)

if(CMAKE_CXX_COMPILER_ID MATCHES Clang)
  function(_torsion_fuzzer name)
    add_executable(${name} ${name}.cpp)
    target_link_libraries(${name} PRIVATE ${ARGN} torsion_warnings)
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  endfunction()
  _torsion_fuzzer(fuzz_config_document ${_fuzz_config_libs})
  _torsion_fuzzer(fuzz_signal_meta ${_fuzz_signal_libs})
  _torsion_fuzzer(fuzz_signal_file ${_fuzz_signal_libs})
  _torsion_fuzzer(fuzz_dds_profile torsiond_dds)
endif()
