# SPDX-License-Identifier: Apache-2.0
cmake_minimum_required(VERSION 3.25)
project(torsion VERSION 0.1.0
        DESCRIPTION "Planet-bearing fault monitoring from carrier torsional vibration"
        LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)   # plugins are shared modules linking libcore
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(TORSION_BUILD_TESTS      "Build the GoogleTest suites (ctest)"           ON)
option(TORSION_BUILD_BENCHMARKS "Build the Google Benchmark suites under bench/" ON)
option(TORSION_WERROR           "Treat compiler warnings as errors (CI)"         OFF)
set(TORSION_SANITIZE "" CACHE STRING "Sanitizers: '' | address,undefined | thread")
option(TORSION_VCAN_QEMU        "Run the SocketCAN tests inside QEMU (vcan)"     ON)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(TorsionWarnings)
include(TorsionSanitizers)
include(TorsionDependencies)

# Where the plugins are installed (relative, so `cmake --install --prefix P` puts them under P);
# torsiond looks for them there, relative to its own binary, when the config names no plugin_dir.
set(TORSION_PLUGIN_INSTALL_RELDIR ${CMAKE_INSTALL_LIBDIR}/torsion/plugins)
set(TORSION_PLUGIN_INSTALL_DIR ${CMAKE_INSTALL_FULL_LIBDIR}/torsion/plugins)
# Plugins built in this tree land here so tests and the demo load them from the build.
set(TORSION_PLUGIN_BUILD_DIR ${PROJECT_BINARY_DIR}/plugins/modules)

if(TORSION_BUILD_TESTS)
  enable_testing()
  include(GoogleTest)
endif()

add_subdirectory(libcore)
add_subdirectory(plugins)
add_subdirectory(daemon)
add_subdirectory(tools)
add_subdirectory(systemd)
if(TORSION_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(TORSION_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

install(DIRECTORY configs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/torsion/configs)
include(TorsionPackaging)
