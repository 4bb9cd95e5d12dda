# SPDX-License-Identifier: Apache-2.0
# SocketCAN tests. The host kernel has no CAN, so the test binaries below are built for the host
# (where their CAN tests skip themselves with a reason and their pure tests run) and are also run
# inside a QEMU guest whose kernel has vcan: one ctest test `vcan.qemu.<name>` per guest boot.
# See docs/vcan-testing.md.

add_executable(torsion_vcan_probe can_probe.c)
target_link_libraries(torsion_vcan_probe PRIVATE torsion_warnings)

add_library(torsion_vcan_env STATIC vcan_env.cpp)
target_include_directories(torsion_vcan_env PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(torsion_vcan_env PRIVATE torsion_warnings)

set(vcan_guest_runs "")  # --run arguments for the guest, filled per binary below
set(vcan_guest_bins "")
set(vcan_guest_files "")

torsion_add_gtest(vcan_socket_can_reader_test
  SOURCES socket_can_reader_test.cpp
  LIBS torsion_socketcan torsion_vcan_env Threads::Threads
  LABELS vcan)
list(APPEND vcan_guest_runs --run "$<TARGET_FILE:vcan_socket_can_reader_test> --gtest_brief=1")

if(TARGET torsiond_pipeline AND TARGET torsion-source-socketcan)
  # Through the daemon's real plugin loader.
  torsion_add_gtest(vcan_socketcan_plugin_test
    SOURCES socketcan_plugin_test.cpp
    LIBS torsiond_pipeline torsion_socketcan torsion_encoder torsion_io torsion_vcan_env nlohmann_json::nlohmann_json
    LABELS vcan)
  add_dependencies(vcan_socketcan_plugin_test torsion-source-socketcan)
  list(APPEND vcan_guest_bins --bin "$<TARGET_FILE:torsion-source-socketcan>")
  list(APPEND vcan_guest_runs --run "$<TARGET_FILE:vcan_socketcan_plugin_test> --gtest_brief=1")

  if(TARGET torsion-canplay)
    # torsion-canplay as a process; its stream sources give the test the oracle, torsion_socketcan
    # (frame_sink.hpp) the candump log parser.
    set(canplay_dir ${PROJECT_SOURCE_DIR}/tools/torsion-canplay)
    torsion_add_gtest(vcan_canplay_test
      SOURCES canplay_test.cpp ${canplay_dir}/stream_sources.cpp
      LIBS torsiond_pipeline torsion_socketcan torsion_model torsion_encoder torsion_io torsion_vcan_env
           nlohmann_json::nlohmann_json
      LABELS vcan)
    target_include_directories(vcan_canplay_test PRIVATE ${canplay_dir})
    target_compile_definitions(vcan_canplay_test PRIVATE TORSION_CANPLAY_EXE="$<TARGET_FILE:torsion-canplay>")
    add_dependencies(vcan_canplay_test torsion-canplay torsion-source-socketcan)
    list(APPEND vcan_guest_bins --bin "$<TARGET_FILE:torsion-canplay>")
    list(APPEND vcan_guest_runs --run "$<TARGET_FILE:vcan_canplay_test> --gtest_brief=1 --gtest_filter=*OnVcan*")

    # End to end: canplay → vcan0 → the daemon's pipeline with the socketcan source → the chain.
    if(TARGET torsion_diag)
      set(TORSION_VCAN_E2E_RECORDING ${CMAKE_CURRENT_BINARY_DIR}/e2e-inner-seed7.tcnt)
      torsion_add_gtest(vcan_socketcan_e2e_test
        SOURCES socketcan_e2e_test.cpp
        LIBS torsiond_pipeline torsion_vcan_env nlohmann_json::nlohmann_json
        LABELS vcan)
      target_compile_definitions(vcan_socketcan_e2e_test PRIVATE
        TORSION_CANPLAY_EXE="$<TARGET_FILE:torsion-canplay>"
        TORSION_VCAN_E2E_RECORDING="${TORSION_VCAN_E2E_RECORDING}")
      add_dependencies(vcan_socketcan_e2e_test torsion-canplay torsion-source-socketcan)
      set(vcan_e2e_args
        --bin "$<TARGET_FILE:torsion-source-socketcan>" --bin "$<TARGET_FILE:torsion-canplay>"
        --file "${TORSION_VCAN_E2E_RECORDING}"
        --run "$<TARGET_FILE:vcan_socketcan_e2e_test> --gtest_brief=1")

      # The simulator plugin as the sender ("can" option) → vcan0 → the socketcan source, beside the
      # simulator's direct channel; same guest boot as the canplay e2e test (a boot costs 6-15 s).
      if(TARGET torsion-source-simulator)
        torsion_add_gtest(vcan_simulator_can_e2e_test
          SOURCES simulator_can_e2e_test.cpp
          LIBS torsiond_pipeline torsion_vcan_env nlohmann_json::nlohmann_json
          LABELS vcan)
        add_dependencies(vcan_simulator_can_e2e_test torsion-source-simulator torsion-source-socketcan)
        list(APPEND vcan_e2e_args
          --bin "$<TARGET_FILE:torsion-source-simulator>"
          --file "${PROJECT_SOURCE_DIR}/configs/paper-gearbox.json"
          --run "$<TARGET_FILE:vcan_simulator_can_e2e_test> --gtest_brief=1")
        if(TARGET test_simulator_can)
          # Its opening-error test on a kernel with CAN (no such interface, rather than no PF_CAN).
          list(APPEND vcan_e2e_args --run "$<TARGET_FILE:test_simulator_can> --gtest_brief=1 --gtest_filter=*Opening*")
        endif()
      endif()
    endif()
  endif()
endif()

if(TARGET torsiond)
  # The example config of the CAN path (simulator → vcan0 → socketcan), document only: its plugins
  # need a kernel with CAN (the guest e2e test runs the same source options through the pipeline).
  add_test(NAME vcan.config.simulator_can
    COMMAND torsiond --check-config ${PROJECT_SOURCE_DIR}/configs/simulator-can.json --skip-plugins)
  set_tests_properties(vcan.config.simulator_can PROPERTIES TIMEOUT 30 LABELS vcan)
endif()

if(TORSION_VCAN_QEMU)
  # The Debian kernel with CAN, fetched with apt-get download once per build tree (at build
  # time, where the network is reachable; ctest itself may run in an empty network namespace).
  # A failed fetch does not break the build: it is recorded, and the vcan.qemu tests then fail
  # with the reason.
  set(TORSION_VCAN_KERNEL_DIR ${CMAKE_CURRENT_BINARY_DIR}/kernel)
  add_custom_target(vcan_kernel ALL
    COMMAND sh -c "'${CMAKE_CURRENT_SOURCE_DIR}/fetch-kernel.sh' '${TORSION_VCAN_KERNEL_DIR}' || echo 'vcan_kernel: WARNING: no test kernel; the vcan.qemu tests will fail'"
    COMMENT "vcan: Debian kernel with CAN for the QEMU tests (downloaded once per build tree)"
    VERBATIM)

  # One guest boot for all SocketCAN test binaries (each boot costs ~6 s under TCG).
  add_test(NAME vcan.qemu.socketcan
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run-in-qemu.sh
            --kernel-dir ${TORSION_VCAN_KERNEL_DIR}
            --work-dir ${CMAKE_CURRENT_BINARY_DIR}/guest-socketcan
            --probe $<TARGET_FILE:torsion_vcan_probe>
            --timeout 200
            ${vcan_guest_bins} ${vcan_guest_files} ${vcan_guest_runs})
  set_tests_properties(vcan.qemu.socketcan PROPERTIES TIMEOUT 240 LABELS "vcan;qemu")

  if(vcan_e2e_args)
    # The recording is made on the host (fast) so that the emulated guest only runs the CAN path.
    add_test(NAME vcan.e2e.recording
      COMMAND torsion-canplay --record ${TORSION_VCAN_E2E_RECORDING} --fault inner --seed 7 --seconds 7.6 --rate max)
    set_tests_properties(vcan.e2e.recording PROPERTIES FIXTURES_SETUP vcan_e2e_recording TIMEOUT 120 LABELS vcan)
    add_test(NAME vcan.qemu.e2e
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run-in-qemu.sh
              --kernel-dir ${TORSION_VCAN_KERNEL_DIR}
              --work-dir ${CMAKE_CURRENT_BINARY_DIR}/guest-e2e
              --probe $<TARGET_FILE:torsion_vcan_probe>
              --timeout 330
              ${vcan_e2e_args})
    set_tests_properties(vcan.qemu.e2e PROPERTIES FIXTURES_REQUIRED vcan_e2e_recording TIMEOUT 370 LABELS "vcan;qemu")
  endif()
endif()
