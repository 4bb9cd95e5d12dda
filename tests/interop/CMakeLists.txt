# SPDX-License-Identifier: Apache-2.0
# Interoperability with other vendors' tools, label "interop":
#   interop.fastdds  a Fast DDS subscriber generated from the shipped IDL by Debian's fastddsgen,
#                    built against Debian's libfastrtps, receives torsiond's indicators and status
#                    on loopback; its values must equal torsion-sub's (docs/topics.md).
#   interop.dbc      configs/can/torsion.dbc decodes torsion-canplay's frames (docs/can-wire-format.md).
# Without their Debian packages (scripts/install-deps installs them) the tests are still declared
# and skip themselves, naming what is missing.
find_program(TORSION_FASTDDSGEN fastddsgen)
# Debian's interpreter: the one that sees the python3-* packages (not a pyenv or venv on PATH).
find_program(TORSION_DEBIAN_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
find_package(fastrtps CONFIG QUIET)
find_package(fastcdr CONFIG QUIET)
set(_missing "")
if(NOT TORSION_FASTDDSGEN)
  list(APPEND _missing "fastddsgen")
endif()
if(NOT TARGET fastrtps OR NOT TARGET fastcdr)
  list(APPEND _missing "libfastrtps-dev/libfastcdr-dev")
endif()

# DBC decode test (docs/can-wire-format.md, "DBC"): torsion-canplay's candump logs decoded with
# configs/can/torsion.dbc by python3-can and python3-canmatrix (scripts/install-deps).
execute_process(COMMAND ${TORSION_DEBIAN_PYTHON3} -c "import can, canmatrix"
                RESULT_VARIABLE _no_can_python OUTPUT_QUIET ERROR_QUIET)
if(_no_can_python)
  add_test(NAME interop.dbc
           COMMAND ${CMAKE_COMMAND} -E echo "SKIP: python3-can or python3-canmatrix not installed (scripts/install-deps)")
  set_tests_properties(interop.dbc PROPERTIES SKIP_REGULAR_EXPRESSION "SKIP:" LABELS interop)
else()
  add_test(NAME interop.dbc
           COMMAND ${TORSION_DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_dbc_decode.py
                   --canplay $<TARGET_FILE:torsion-canplay> --dbc ${PROJECT_SOURCE_DIR}/configs/can/torsion.dbc
                   --work-dir ${CMAKE_CURRENT_BINARY_DIR}/dbc)
  set_tests_properties(interop.dbc PROPERTIES TIMEOUT 120 LABELS "interop;can")
endif()

set(_driver ${CMAKE_CURRENT_SOURCE_DIR}/run_fastdds_interop.py)
if(_missing)
  string(REPLACE ";" ", " _missing "${_missing}")
  add_test(NAME interop.fastdds
           COMMAND ${CMAKE_COMMAND} -E echo "SKIP: not installed: ${_missing} (scripts/install-deps)")
  set_tests_properties(interop.fastdds PROPERTIES SKIP_REGULAR_EXPRESSION "SKIP:" LABELS interop)
  return()
endif()

# fastddsgen writes one .h/.cxx and one PubSubTypes pair per IDL file (common.idl included).
set(_idl_dir ${PROJECT_SOURCE_DIR}/daemon/dds/idl/torsion)
set(_gen_dir ${CMAKE_CURRENT_BINARY_DIR}/fastdds/torsion)
set(_idl_names common fault_indicators order_spectrum status alarm)
set(_idl_files "")
set(_gen_sources "")
foreach(n IN LISTS _idl_names)
  list(APPEND _idl_files ${_idl_dir}/${n}.idl)
  list(APPEND _gen_sources ${_gen_dir}/${n}.cxx)
  if(NOT n STREQUAL "common")  # no topic type in common.idl: no PubSubTypes
    list(APPEND _gen_sources ${_gen_dir}/${n}PubSubTypes.cxx)
  endif()
endforeach()
add_custom_command(
  OUTPUT ${_gen_sources}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_gen_dir}
  # Case-insensitive identifiers (no -cs): the IDL must be legal for every IDL compiler.
  COMMAND ${TORSION_FASTDDSGEN} -replace -I ${_idl_dir} -d ${_gen_dir} ${_idl_files}
  DEPENDS ${_idl_files}
  COMMENT "fastddsgen: Fast DDS types from the shipped IDL"
  VERBATIM)

# Generated code: not ours, so not compiled with the project's warnings.
add_library(torsion_fastdds_types STATIC ${_gen_sources})
target_include_directories(torsion_fastdds_types SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/fastdds)
target_link_libraries(torsion_fastdds_types PUBLIC fastrtps fastcdr)

add_executable(torsion-fastdds-sub fastdds_sub.cpp fastdds_json.cpp)
target_link_libraries(torsion-fastdds-sub PRIVATE torsion_fastdds_types CLI11::CLI11 nlohmann_json::nlohmann_json
                      torsion_warnings)

add_test(NAME interop.fastdds
         COMMAND ${TORSION_DEBIAN_PYTHON3} ${_driver}
                 --torsiond $<TARGET_FILE:torsiond> --torsion-sub $<TARGET_FILE:torsion-sub>
                 --fastdds-sub $<TARGET_FILE:torsion-fastdds-sub>
                 --config ${PROJECT_SOURCE_DIR}/configs/torsiond.json
                 --profile ${PROJECT_SOURCE_DIR}/configs/dds/fastdds-loopback.xml
                 --plugin-dir ${TORSION_PLUGIN_BUILD_DIR}
                 --work-dir ${CMAKE_CURRENT_BINARY_DIR}/run)
set_tests_properties(interop.fastdds PROPERTIES TIMEOUT 240 LABELS "interop;dds;e2e")
add_dependencies(torsion-fastdds-sub torsiond torsion-sub torsion-source-simulator)
