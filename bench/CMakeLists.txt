# SPDX-License-Identifier: Apache-2.0
# Google Benchmark suites: speed targets are measured here, never as timed tests.
function(torsion_add_benchmark name)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_link_libraries(${name} PRIVATE ${B_LIBS} benchmark::benchmark torsion_warnings)
endfunction()

foreach(part model encoder dsp diag io daemon dds history)
  add_subdirectory(${part})
endforeach()
