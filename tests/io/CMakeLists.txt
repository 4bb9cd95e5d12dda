# SPDX-License-Identifier: Apache-2.0
torsion_add_gtest(test_io
  SOURCES test_spsc_ring.cpp test_window_scheduler.cpp test_can_codec.cpp test_counter_record.cpp
          test_ticks_to_ias.cpp
  LIBS torsion::io)
# Randomised robustness (millions of random/mutated frames and bytes): the gcc build's fuzzing.
torsion_add_gtest(test_io_random SOURCES test_can_random.cpp LIBS torsion::io TIMEOUT 600)
# Two threads. Label tsan: scripts/test runs it under TORSION_SANITIZE=thread.
torsion_add_gtest(test_io_ring_stress SOURCES test_spsc_ring_stress.cpp LIBS torsion::io Threads::Threads
  LABELS tsan TIMEOUT 600)

# libFuzzer targets, clang only (the gcc build relies on test_io_random).
if(CMAKE_CXX_COMPILER_ID MATCHES Clang)
  foreach(f fuzz_can_decoder fuzz_counter_record)
    add_executable(${f} fuzz/${f}.cpp)
    target_link_libraries(${f} PRIVATE torsion::io torsion_warnings)
    target_compile_options(${f} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(${f} PRIVATE -fsanitize=fuzzer,address,undefined)
  endforeach()
endif()
# Every interleaving of a small producer/consumer pair on a weak memory model (issue 13).
torsion_add_gtest(test_io_ring_model SOURCES test_spsc_ring_model.cpp weak_memory_model.cpp
  LIBS torsion::io Threads::Threads TIMEOUT 300)
