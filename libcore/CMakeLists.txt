# SPDX-License-Identifier: Apache-2.0
# libcore is pure: models, DSP, diagnosis, codecs, config. No threads, sockets or DDS.
# One static library per module so a module builds and tests on its own; torsion_core
# aggregates them for the daemon and the tools.
# Headers sit beside their sources and are included as "module/file.hpp".

function(torsion_core_module name)
  add_library(torsion_${name} STATIC ${ARGN})
  target_include_directories(torsion_${name} PUBLIC ${PROJECT_SOURCE_DIR}/libcore)
  target_link_libraries(torsion_${name} PRIVATE torsion_warnings)
  add_library(torsion::${name} ALIAS torsion_${name})
endfunction()

add_subdirectory(config)
add_subdirectory(model)
add_subdirectory(encoder)
add_subdirectory(dsp)
add_subdirectory(diag)
add_subdirectory(io)
add_subdirectory(signal)
add_subdirectory(source)

add_library(torsion_core INTERFACE)
foreach(m config model encoder dsp diag io signal source)
  target_link_libraries(torsion_core INTERFACE torsion_${m})
endforeach()
add_library(torsion::core ALIAS torsion_core)
