# SPDX-License-Identifier: Apache-2.0
# cmake -DBUILD=<build dir> -DSOURCE=<source dir> -DLIBDIR=lib -DSYSCONFDIR=etc -DPLUGINS=a,b
#       -DINSTALLED_TORSIOND=<configure-time path of torsiond> -P check_install.cmake
# `cmake --install BUILD --prefix P` must put everything under P (plugins and the default config
# used to land at the configure-time prefix, their DESTINATIONs being absolute), the installed
# torsiond must find its plugins there (relative to itself) when checking the installed default
# config, and the installed unit must pass systemd-analyze verify (ExecStart pointed at P's torsiond).
# P is outside the build tree on purpose: a torsiond run from the build tree uses the build's plugins.
if(DEFINED ENV{TMPDIR})
  set(tmp "$ENV{TMPDIR}")
else()
  set(tmp /tmp)
endif()
string(RANDOM LENGTH 8 tag)
set(P "${tmp}/torsion-install-test-${tag}")
file(REMOVE_RECURSE "${P}")

function(fail what)
  file(REMOVE_RECURSE "${P}")
  message(FATAL_ERROR "${what}")
endfunction()

execute_process(COMMAND ${CMAKE_COMMAND} --install "${BUILD}" --prefix "${P}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  fail("cmake --install --prefix ${P} failed (exit ${rc}):\n${err}")
endif()
# Nothing outside P: every "Installing:"/"Up-to-date:" line names a path under it.
string(REGEX MATCHALL "(Installing|Up-to-date): [^\n]*" lines "${out}")
foreach(line ${lines})
  string(REGEX REPLACE "^[^:]*: " "" path "${line}")
  string(FIND "${path}" "${P}/" at)
  if(NOT at EQUAL 0)
    fail("installed outside the prefix ${P}: ${path}")
  endif()
endforeach()

set(expected bin/torsiond bin/torsion-sim bin/torsion-sub "${SYSCONFDIR}/torsion/torsiond.json"
             lib/systemd/system/torsiond.service)
string(REPLACE "," ";" plugins "${PLUGINS}")
foreach(p ${plugins})
  list(APPEND expected "${LIBDIR}/torsion/plugins/libtorsion-source-${p}.so")
endforeach()
foreach(f ${expected})
  if(NOT EXISTS "${P}/${f}")
    fail("not installed under the prefix: ${P}/${f}")
  endif()
endforeach()

# The installed daemon on the installed default config: every source's plugin is loaded from P.
execute_process(COMMAND "${P}/bin/torsiond" --check-config "${P}/${SYSCONFDIR}/torsion/torsiond.json"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  fail("installed torsiond --check-config on the installed default config failed (exit ${rc}):\n${out}${err}")
endif()
message("${out}")

# The installed unit, with its ExecStart (the configure-time path) pointed at P's torsiond.
find_program(SYSTEMD_ANALYZE systemd-analyze)
if(SYSTEMD_ANALYZE)
  execute_process(COMMAND ${CMAKE_COMMAND} -DMODE=verify -DUNIT=${P}/lib/systemd/system/torsiond.service
                          -DINSTALLED=${INSTALLED_TORSIOND} -DBUILT=${P}/bin/torsiond -DWORK=${P}/unit-check
                          -P ${SOURCE}/tests/systemd/check_unit.cmake
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message("${out}${err}")
  if(NOT rc EQUAL 0)
    fail("systemd-analyze verify failed on the installed unit")
  endif()
else()
  message("systemd-analyze not found: the installed unit was not verified (scripts/install-deps installs it)")
endif()
file(REMOVE_RECURSE "${P}")
message("cmake --install --prefix: everything under the prefix, plugins found by the installed torsiond")
