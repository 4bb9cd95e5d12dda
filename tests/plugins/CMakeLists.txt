# SPDX-License-Identifier: Apache-2.0
# Source plugins and the pipeline, through the real loader with real modules.
# Test-only modules are built into their own directory (never installed, never in the product's
# plugin dir) with the same properties torsion_add_source_plugin() gives real plugins.
set(TORSION_TEST_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR}/modules)
set(_test_plugins)
foreach(p test_good test_throw test_stall test_bad_abi test_no_entry)
  add_library(torsion-source-${p} MODULE modules/${p}.cpp)
  target_link_libraries(torsion-source-${p} PRIVATE torsion_source torsion_warnings)
  set_target_properties(torsion-source-${p} PROPERTIES
    PREFIX "lib" OUTPUT_NAME "torsion-source-${p}"
    LIBRARY_OUTPUT_DIRECTORY ${TORSION_TEST_PLUGIN_DIR}
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  target_link_options(torsion-source-${p} PRIVATE -Wl,--exclude-libs,ALL)
  list(APPEND _test_plugins torsion-source-${p})
endforeach()

torsion_add_gtest(test_plugin_loader
  SOURCES test_plugin_loader.cpp
  LIBS torsiond_plugin_loader
  LABELS plugins)
target_compile_definitions(test_plugin_loader PRIVATE TORSION_TEST_PLUGIN_DIR="${TORSION_TEST_PLUGIN_DIR}")
add_dependencies(test_plugin_loader ${_test_plugins})

torsion_add_gtest(test_pipeline
  SOURCES test_pipeline.cpp
  LIBS torsiond_pipeline
  LABELS plugins)
target_compile_definitions(test_pipeline PRIVATE TORSION_TEST_PLUGIN_DIR="${TORSION_TEST_PLUGIN_DIR}")
add_dependencies(test_pipeline ${_test_plugins})

# Its own binary: it replaces operator new/delete with a quarantine (issue 13).
torsion_add_gtest(test_pipeline_abandon
  SOURCES test_pipeline_abandon.cpp
  LIBS torsiond_pipeline
  LABELS plugins)
target_compile_definitions(test_pipeline_abandon PRIVATE TORSION_TEST_PLUGIN_DIR="${TORSION_TEST_PLUGIN_DIR}")
add_dependencies(test_pipeline_abandon ${_test_plugins})

set(_shipped_plugins)
foreach(p simulator counter_card replay)
  if(TARGET torsion-source-${p})
    list(APPEND _shipped_plugins torsion-source-${p})
  endif()
endforeach()
torsion_add_gtest(test_source_plugins
  SOURCES test_source_plugins.cpp
  LIBS torsiond_plugin_loader torsion_io
  LABELS plugins
  TIMEOUT 600)
add_dependencies(test_source_plugins ${_shipped_plugins})

if(TARGET torsion-source-simulator)
  torsion_add_gtest(test_pipeline_e2e
    SOURCES test_pipeline_e2e.cpp
    LIBS torsiond_pipeline
    LABELS plugins integration
    TIMEOUT 900)
  add_dependencies(test_pipeline_e2e torsion-source-simulator)
  # Issue 11: speed bands on the virtual gearbox at two operating points (a torque schedule).
  torsion_add_gtest(test_operating_states_e2e
    SOURCES test_operating_states_e2e.cpp
    LIBS torsiond_pipeline
    LABELS plugins integration
    TIMEOUT 600)
  add_dependencies(test_operating_states_e2e torsion-source-simulator)
endif()

if(TARGET torsion-source-simulator)
  # The simulator's CAN output: options, the opening error on this host, frames via a candump log.
  torsion_add_gtest(test_simulator_can
    SOURCES test_simulator_can.cpp
    LIBS torsiond_pipeline torsion_socketcan torsion_io
    LABELS plugins
    TIMEOUT 300)
  add_dependencies(test_simulator_can torsion-source-simulator)
endif()

if(TARGET torsion-source-simulator)
  # The simulator's fault schedule: options and pointers, healthy until the onset, and the shipped
  # configs/torsiond.json end to end (teach-in on the healthy gearbox, then the alarm).
  torsion_add_gtest(test_simulator_schedule
    SOURCES test_simulator_schedule.cpp
    LIBS torsiond_pipeline
    LABELS plugins integration
    TIMEOUT 900)
  add_dependencies(test_simulator_schedule torsion-source-simulator)
endif()
