# SPDX-License-Identifier: Apache-2.0
foreach(tool torsion-sim torsion-analyze torsion-sub torsion-canplay)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${tool}/CMakeLists.txt)
    add_subdirectory(${tool})
  endif()
endforeach()
