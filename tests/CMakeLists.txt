# SPDX-License-Identifier: Apache-2.0
# One folder per part, each owning its CMakeLists. torsion_add_gtest() is the one way
# a GoogleTest binary is declared, so every suite reaches ctest the same way.
# TORSION_SHARED_DATA_DIR: the team's shared data (../shared/data beside the clone); tests that
# need it skip themselves with a reason when it is absent.
get_filename_component(_shared "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)
set(TORSION_SHARED_DATA_DIR "${_shared}" CACHE PATH "Shared measured data (CWRU, MFPT, simulated)")
set(TORSION_TEST_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data")

function(torsion_add_gtest name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gmock GTest::gtest_main torsion_warnings)
  target_compile_definitions(${name} PRIVATE
    TORSION_SHARED_DATA_DIR="${TORSION_SHARED_DATA_DIR}"
    TORSION_TEST_DATA_DIR="${TORSION_TEST_DATA_DIR}"
    TORSION_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    TORSION_BINARY_DIR="${PROJECT_BINARY_DIR}"
    TORSION_PLUGIN_BUILD_DIR="${TORSION_PLUGIN_BUILD_DIR}")
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT ${T_TIMEOUT} LABELS "${T_LABELS}")
endfunction()

foreach(part config model encoder dsp diag io signal daemon history plugins dds interop tools web systemd install vcan fuzz)
  add_subdirectory(${part})
endforeach()
