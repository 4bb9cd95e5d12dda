# SPDX-License-Identifier: Apache-2.0
# The daemon wires libcore to plugins and to DDS: dds (publisher, IDL), pipeline (loader, threads,
# rings), app (main, config, lifecycle). Order matters: app links what the others define.
foreach(part dds pipeline app)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
