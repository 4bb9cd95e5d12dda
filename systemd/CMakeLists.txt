# SPDX-License-Identifier: Apache-2.0
# The systemd unit, generated with the install paths, installed into <prefix>/lib/systemd/system.
# tests/systemd checks it with systemd-analyze (verify; security exposure <= 2.0).
set(TORSIOND_INSTALLED ${CMAKE_INSTALL_FULL_BINDIR}/torsiond)
set(TORSIOND_CONFIG ${CMAKE_INSTALL_FULL_SYSCONFDIR}/torsion/torsiond.json)
set(TORSION_DOC_DIR ${CMAKE_INSTALL_FULL_DOCDIR})
configure_file(torsiond.service.in ${CMAKE_CURRENT_BINARY_DIR}/torsiond.service @ONLY)
set(TORSIOND_UNIT_FILE ${CMAKE_CURRENT_BINARY_DIR}/torsiond.service PARENT_SCOPE)
set(TORSIOND_UNIT_INSTALLED_BINARY ${TORSIOND_INSTALLED} PARENT_SCOPE)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/torsiond.service DESTINATION lib/systemd/system)
