# SPDX-License-Identifier: Apache-2.0
# torsion-web: dashboard page + Foxglove WebSocket bridge (docs/dashboard.md). Boost.Beast/Asio
# (header-only, Debian's libboost-dev) serve HTTP and WebSocket on one port; the page's chart
# library, uPlot, comes from npm (web/package-lock.json, installed by scripts/install-deps) and is
# copied into the build tree's www/ beside the page: the tool serves it, nothing is fetched at
# build or run time, and nothing built is committed.
set(_web ${CMAKE_CURRENT_SOURCE_DIR}/web)
set(_uplot ${_web}/node_modules/uplot/dist)
find_package(Boost 1.74 QUIET)
if(NOT Boost_FOUND OR NOT EXISTS ${_uplot}/uPlot.iife.min.js)
  message(WARNING "torsion-web is not built: it needs libboost-dev and uPlot in ${_web}/node_modules "
                  "(scripts/install-deps installs both)")
  return()
endif()

# The parts without I/O, unit-tested (tests/web).
add_library(torsion_web_core STATIC foxglove.cpp schemas.cpp access.cpp options.cpp static_files.cpp)
# GCC 12 under ASan reports boost::optional in Beast's basic_parser (a system header, inlined
# into our code) as maybe-uninitialized: a known false positive that -Werror would turn into a
# failed sanitizer build. Everything that includes Beast links this library.
target_compile_options(torsion_web_core PUBLIC $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
target_include_directories(torsion_web_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(torsion_web_core
  PUBLIC torsiond_dds torsiond_history nlohmann_json::nlohmann_json Boost::headers
  PRIVATE CLI11::CLI11 torsion_warnings)

# The HTTP/WebSocket sessions without DDS, so a test can drive them over a real socket.
add_library(torsion_web_server STATIC history_feed.cpp http_session.cpp ws_session.cpp)
target_link_libraries(torsion_web_server PUBLIC torsion_web_core Threads::Threads PRIVATE torsion_warnings)

include(GNUInstallDirs)
set(_installed_www ${CMAKE_INSTALL_FULL_DATADIR}/torsion/web)
add_executable(torsion-web main.cpp bridge.cpp)
target_compile_definitions(torsion-web PRIVATE TORSION_WEB_INSTALLED_WWW="${_installed_www}")
target_link_libraries(torsion-web PRIVATE torsion_web_server torsion_warnings)

set(_page index.html app.js charts.js style.css)
set(_www ${CMAKE_CURRENT_BINARY_DIR}/www)
set(_www_files "")
foreach(f IN LISTS _page)
  list(APPEND _www_files ${_www}/${f})
  add_custom_command(OUTPUT ${_www}/${f} COMMAND ${CMAKE_COMMAND} -E copy ${_web}/${f} ${_www}/${f}
                     DEPENDS ${_web}/${f} VERBATIM)
endforeach()
foreach(f uPlot.iife.min.js uPlot.min.css)
  list(APPEND _www_files ${_www}/${f})
  add_custom_command(OUTPUT ${_www}/${f} COMMAND ${CMAKE_COMMAND} -E copy ${_uplot}/${f} ${_www}/${f}
                     DEPENDS ${_uplot}/${f} VERBATIM)
endforeach()
add_custom_target(torsion-web-page DEPENDS ${_www_files})
add_dependencies(torsion-web torsion-web-page)

install(TARGETS torsion-web RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${_www_files} DESTINATION ${CMAKE_INSTALL_DATADIR}/torsion/web)
install(FILES ${_uplot}/../LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/torsion/web RENAME uPlot.LICENSE)
