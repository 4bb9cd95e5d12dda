# SPDX-License-Identifier: Apache-2.0
# The generated unit must pass `systemd-analyze verify` (with ExecStart pointing at the built
# torsiond, since the installed one need not exist) and `systemd-analyze security --offline=yes`
# must rate it at an overall exposure of at most 2.0. Skipped (code 77) only without systemd-analyze.
foreach(mode verify security)
  add_test(NAME systemd_unit_${mode}
           COMMAND ${CMAKE_COMMAND} -DMODE=${mode} -DUNIT=${TORSIOND_UNIT_FILE}
                   -DINSTALLED=${TORSIOND_UNIT_INSTALLED_BINARY} -DBUILT=$<TARGET_FILE:torsiond>
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/${mode} -DMAX_EXPOSURE=2.0
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_unit.cmake)
  set_tests_properties(systemd_unit_${mode} PROPERTIES SKIP_RETURN_CODE 77 LABELS systemd TIMEOUT 120)
endforeach()
