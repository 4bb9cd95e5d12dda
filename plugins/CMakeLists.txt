# SPDX-License-Identifier: Apache-2.0
# Each source is a shared module in its own folder, loaded by name at run time.
# torsion_add_source_plugin(name SOURCES ... LIBS ...) builds libtorsion-source-<name>.so
# into TORSION_PLUGIN_BUILD_DIR and installs it into TORSION_PLUGIN_INSTALL_RELDIR (under the prefix).
function(torsion_add_source_plugin name)
  cmake_parse_arguments(P "" "" "SOURCES;LIBS" ${ARGN})
  add_library(torsion-source-${name} MODULE ${P_SOURCES})
  target_link_libraries(torsion-source-${name} PRIVATE ${P_LIBS} torsion_warnings)
  # A module exports only its entry point, not the libcore it links statically.
  target_link_options(torsion-source-${name} PRIVATE -Wl,--exclude-libs,ALL)
  target_include_directories(torsion-source-${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
  set_target_properties(torsion-source-${name} PROPERTIES
    PREFIX "lib" OUTPUT_NAME "torsion-source-${name}"
    LIBRARY_OUTPUT_DIRECTORY ${TORSION_PLUGIN_BUILD_DIR}
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  install(TARGETS torsion-source-${name} LIBRARY DESTINATION ${TORSION_PLUGIN_INSTALL_RELDIR})
endfunction()

foreach(plugin simulator socketcan counter_card replay)
  add_subdirectory(${plugin})
endforeach()
