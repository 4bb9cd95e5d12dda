# SPDX-License-Identifier: Apache-2.0
# torsion-web (tools/torsion-web, docs/dashboard.md):
#   test_web_*       unit tests of the protocol framing, the JSON Schemas, the CLI and token checks,
#                    and the sessions over a real socket without DDS (test_web_server)
#   web.foxglove     @foxglove/ws-protocol's client (node) against torsion-web beside a torsiond on
#                    the virtual gearbox: every advertised topic, schemas, values vs torsion-sub
#   web.browser      headless Chromium (Debian's, driven by playwright-core) loads the page against
#                    the same setup: tiles, trends, markers at the published frequencies, an alarm;
#                    leaves web-browser/torsion-web.png as the test's screenshot
# DDS domains 60..69 (the other DDS tests use 100..230), each run its own partition.
if(NOT TARGET torsion-web)  # not built without Boost or the npm packages (a configure warning says so)
  return()
endif()
torsion_add_gtest(test_web_foxglove SOURCES test_web_foxglove.cpp LIBS torsion_web_core TIMEOUT 60)
torsion_add_gtest(test_web_schemas SOURCES test_web_schemas.cpp LIBS torsion_web_core TIMEOUT 60)
torsion_add_gtest(test_web_access SOURCES test_web_access.cpp LIBS torsion_web_core TIMEOUT 60)
torsion_add_gtest(test_web_server SOURCES test_web_server.cpp LIBS torsion_web_server TIMEOUT 60)

# The node tests: Debian's node, the packages of tools/torsion-web/web/node_modules (npm ci in
# scripts/install-deps). Without them the tests are declared and skip, naming what is missing.
find_program(TORSION_NODE node)
set(_modules ${PROJECT_SOURCE_DIR}/tools/torsion-web/web/node_modules)
set(_env
  TORSION_WEB_NODE_MODULES=${_modules}
  TORSION_WEB_WORK_DIR=${CMAKE_CURRENT_BINARY_DIR}
  TORSION_SOURCE_DIR=${PROJECT_SOURCE_DIR}
  TORSION_PLUGIN_DIR=${TORSION_PLUGIN_BUILD_DIR}
  TORSIOND_EXE=$<TARGET_FILE:torsiond>
  TORSION_WEB_EXE=$<TARGET_FILE:torsion-web>
  TORSION_SUB_EXE=$<TARGET_FILE:torsion-sub>)
foreach(t foxglove browser)
  set(_missing "")
  if(NOT TORSION_NODE)
    set(_missing "node")
  elseif(NOT EXISTS ${_modules}/@foxglove/ws-protocol OR NOT EXISTS ${_modules}/playwright-core)
    set(_missing "the npm packages of tools/torsion-web/web (scripts/install-deps)")
  elseif(t STREQUAL "browser" AND NOT EXISTS /usr/bin/chromium)
    set(_missing "Debian's chromium (scripts/install-deps)")
  endif()
  if(_missing)
    add_test(NAME web.${t} COMMAND ${CMAKE_COMMAND} -E echo "SKIP: ${_missing} not installed")
    set_tests_properties(web.${t} PROPERTIES SKIP_REGULAR_EXPRESSION "SKIP:" LABELS "web;dds")
  else()
    add_test(NAME web.${t} COMMAND ${TORSION_NODE} --test --test-reporter=spec ${CMAKE_CURRENT_SOURCE_DIR}/${t}.test.mjs)
    set_tests_properties(web.${t} PROPERTIES ENVIRONMENT "${_env}" TIMEOUT 150 LABELS "web;dds")
  endif()
endforeach()
