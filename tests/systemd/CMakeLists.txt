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

# The installed service under a real systemd: a Debian 12 root (made at build time, once per build
# tree, where the archive is reachable; ctest may run in an empty network namespace), torsion
# installed into it with DESTDIR, booted with systemd-nspawn on a private network. Skipped (77)
# with the reason when the root could not be made, nspawn is refused or the test is not root.
# docs/operations.md, "Tested under systemd".
option(TORSION_SYSTEMD_NSPAWN "Boot the installed unit in a systemd-nspawn container (ctest -L systemd)" ON)
if(TORSION_SYSTEMD_NSPAWN AND TARGET torsiond AND TARGET torsion-sub AND TARGET torsion-source-simulator)
  set(TORSION_NSPAWN_CACHE ${CMAKE_CURRENT_BINARY_DIR}/nspawn)
  # The root gets the Debian packages of the libraries these load (make-rootfs.sh, ldd).
  set(nspawn_targets torsiond torsion-sub)
  foreach(p simulator socketcan counter_card replay)
    if(TARGET torsion-source-${p})
      list(APPEND nspawn_targets torsion-source-${p})
    endif()
  endforeach()
  set(nspawn_elves "")
  foreach(t ${nspawn_targets})
    list(APPEND nspawn_elves $<TARGET_FILE:${t}>)
  endforeach()
  # Checked again only when one of those files changes. A failed debootstrap does not break the
  # build: it is recorded, the check runs again next build, and the test skips with the reason.
  set(nspawn_checked ${TORSION_NSPAWN_CACHE}/root.checked)
  add_custom_command(OUTPUT ${nspawn_checked}
    COMMAND sh -c "'${CMAKE_CURRENT_SOURCE_DIR}/make-rootfs.sh' \"$@\" && touch '${nspawn_checked}' || echo 'systemd_nspawn_root: WARNING: no Debian root; the systemd.nspawn test will skip'"
            make-rootfs ${TORSION_NSPAWN_CACHE} ${nspawn_elves}
    DEPENDS ${nspawn_targets} ${CMAKE_CURRENT_SOURCE_DIR}/make-rootfs.sh
    COMMENT "systemd: Debian 12 root for the nspawn test (debootstrap once per build tree)"
    VERBATIM)
  add_custom_target(systemd_nspawn_root ALL DEPENDS ${nspawn_checked})

  add_test(NAME systemd.nspawn
    COMMAND /usr/bin/python3 -B ${CMAKE_CURRENT_SOURCE_DIR}/nspawn_test.py
            --root ${TORSION_NSPAWN_CACHE}/root
            --root-error ${TORSION_NSPAWN_CACHE}/rootfs-error.txt
            --build-dir ${PROJECT_BINARY_DIR}
            --cmake ${CMAKE_COMMAND}
            --work-dir ${CMAKE_CURRENT_BINARY_DIR}/nspawn-run
            --config ${CMAKE_INSTALL_FULL_SYSCONFDIR}/torsion/torsiond.json
            --sub ${CMAKE_INSTALL_FULL_BINDIR}/torsion-sub)
  set_tests_properties(systemd.nspawn PROPERTIES SKIP_RETURN_CODE 77 LABELS systemd TIMEOUT 480)
endif()
