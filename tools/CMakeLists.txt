# SPDX-License-Identifier: Apache-2.0
add_subdirectory(common)
foreach(tool torsion-sim torsion-analyze torsion-sub torsion-canplay torsion-trend torsion-web)
  add_subdirectory(${tool})
endforeach()
