# SPDX-License-Identifier: Apache-2.0
foreach(tool torsion-sim torsion-analyze torsion-sub torsion-canplay)
  add_subdirectory(${tool})
endforeach()
