# SPDX-License-Identifier: Apache-2.0
# `cmake --install <build> --prefix P` lands wholly under P, and what it installs works from there.
# Needs every installed target built (a full build, as scripts/test does).
# With prefix /usr the config goes to /etc (outside any prefix) by design: nothing to check then.
if(NOT CMAKE_INSTALL_FULL_SYSCONFDIR STREQUAL "${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_SYSCONFDIR}")
  message(STATUS "torsion: install_prefix test not added (sysconfdir ${CMAKE_INSTALL_FULL_SYSCONFDIR} is outside the prefix)")
  return()
endif()
set(_plugins)
foreach(p simulator socketcan counter_card replay)
  if(TARGET torsion-source-${p})
    list(APPEND _plugins ${p})
  endif()
endforeach()
string(REPLACE ";" "," _plugins_arg "${_plugins}")  # a list would be split on the command line
add_test(NAME install_prefix
         COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSOURCE=${PROJECT_SOURCE_DIR}
                 -DLIBDIR=${CMAKE_INSTALL_LIBDIR} -DSYSCONFDIR=${CMAKE_INSTALL_SYSCONFDIR}
                 "-DPLUGINS=${_plugins_arg}" -DINSTALLED_TORSIOND=${TORSIOND_UNIT_INSTALLED_BINARY}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_install.cmake)
set_tests_properties(install_prefix PROPERTIES LABELS "install;systemd" TIMEOUT 120)
