# SPDX-License-Identifier: Apache-2.0
# Install layout and the Debian package (`cpack -G DEB` in the build tree).
#
#   <prefix>/bin/torsiond, torsion-*              daemon/app, tools/*
#   <libdir>/torsion/plugins/libtorsion-source-*.so   plugins/CMakeLists.txt
#   <prefix>/lib/systemd/system/torsiond.service  systemd/CMakeLists.txt
#   <sysconfdir>/torsion/torsiond.json            the default config (below); /etc for prefix /usr
#   <datadir>/torsion/configs/                    example configs
#   <docdir>/                                     docs/*.md
#
# GNUInstallDirs maps sysconfdir to /etc only in its FULL form (and only for prefix /usr), so the
# config is installed to CMAKE_INSTALL_FULL_SYSCONFDIR — the same path torsiond and the unit use by
# default. The paths compiled into torsiond and the unit come from CMAKE_INSTALL_PREFIX, so the
# package is built for that same prefix: configure with -DCMAKE_INSTALL_PREFIX=/usr for a system
# package (/usr/bin, /etc/torsion); the default /usr/local gives a coherent /usr/local package.
# The install DESTINATION is relative (under whatever `cmake --install --prefix` says) except for
# prefix /usr, whose sysconfdir is /etc, outside the prefix.
set(TORSION_CONFIG_INSTALL_DIR ${CMAKE_INSTALL_FULL_SYSCONFDIR}/torsion)
if(CMAKE_INSTALL_FULL_SYSCONFDIR STREQUAL "${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_SYSCONFDIR}")
  set(_config_destination ${CMAKE_INSTALL_SYSCONFDIR}/torsion)
else()
  set(_config_destination ${TORSION_CONFIG_INSTALL_DIR})
endif()
install(FILES ${PROJECT_SOURCE_DIR}/configs/torsiond.json DESTINATION ${_config_destination})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR} FILES_MATCHING PATTERN "*.md")

set(CPACK_PACKAGE_NAME torsion)
set(CPACK_PACKAGE_VENDOR "torsion developers")
# lintian refuses a maintainer address at localhost (bogus-mail-host); example.org is reserved for
# placeholders like this one.
set(CPACK_PACKAGE_CONTACT "torsion developers <torsion@example.org>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGE_DESCRIPTION "torsiond watches planetary gearboxes for planet-bearing faults through the \
torsional vibration of the carrier arm and publishes fault indicators, spectra and alarms as DDS topics.")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGING_INSTALL_PREFIX ${CMAKE_INSTALL_PREFIX})
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_HOMEPAGE "https://localhost/torsion")
# Runtime library dependencies come from dpkg-shlibdeps (dpkg-dev, part of build-essential).
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "systemd")
# What lintian requires of any .deb (scripts/check-deb): stripped binaries (the build type keeps
# debug info in the tree, not in the package), a copyright file and a changelog in the doc dir.
set(CPACK_STRIP_FILES ON)
set(_debdoc ${PROJECT_BINARY_DIR}/debian-doc)
file(WRITE ${_debdoc}/copyright
"Format: https://www.debian.org/doc/packaging-manuals/copyright-format/1.0/
Upstream-Name: torsion

Files: *
Copyright: torsion developers
License: Apache-2.0
 On Debian systems, the full text of the Apache License, Version 2.0 is in
 /usr/share/common-licenses/Apache-2.0.
")
string(TIMESTAMP _deb_date "%a, %d %b %Y 00:00:00 +0000" UTC)
file(WRITE ${_debdoc}/changelog
"torsion (${PROJECT_VERSION}) unstable; urgency=medium

  * Built from the torsion source tree; see its git history for the changes.

 -- ${CPACK_PACKAGE_CONTACT}  ${_deb_date}
")
# -n: no name or time stamp in the gzip header (reproducible); -9: lintian wants maximum compression.
execute_process(COMMAND gzip -9nf ${_debdoc}/changelog RESULT_VARIABLE _gz)
install(FILES ${_debdoc}/copyright DESTINATION ${CMAKE_INSTALL_DOCDIR})
if(_gz EQUAL 0)
  install(FILES ${_debdoc}/changelog.gz DESTINATION ${CMAKE_INSTALL_DOCDIR})
endif()

# Maintainer scripts: the config is a conffile (local edits survive upgrades); systemd is told about
# the unit, which is not enabled or started by installing (the operator does, after editing it).
set(_deb ${PROJECT_BINARY_DIR}/debian)
file(WRITE ${_deb}/conffiles "${TORSION_CONFIG_INSTALL_DIR}/torsiond.json\n")
file(WRITE ${_deb}/postinst "#!/bin/sh\nset -e\nif [ -d /run/systemd/system ]; then systemctl daemon-reload || true; fi\n")
file(WRITE ${_deb}/prerm "#!/bin/sh\nset -e\nif [ -d /run/systemd/system ] && [ \"$1\" = remove ]; then systemctl stop torsiond.service || true; fi\n")
file(WRITE ${_deb}/postrm "#!/bin/sh\nset -e\nif [ -d /run/systemd/system ]; then systemctl daemon-reload || true; fi\n")
file(CHMOD ${_deb}/postinst ${_deb}/prerm ${_deb}/postrm
     PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
set(_extra ${_deb}/postinst ${_deb}/prerm ${_deb}/postrm)
string(FIND "${TORSION_CONFIG_INSTALL_DIR}" "/etc/" _in_etc)
if(_in_etc EQUAL 0)
  list(APPEND _extra ${_deb}/conffiles)  # dpkg only takes conffiles under /etc
endif()
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA "${_extra}")
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
if(NOT CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  message(STATUS "torsion: the .deb installs under ${CMAKE_INSTALL_PREFIX}; configure with -DCMAKE_INSTALL_PREFIX=/usr for /usr/bin and /etc/torsion")
endif()
include(CPack)
