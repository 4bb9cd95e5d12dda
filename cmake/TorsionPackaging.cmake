# SPDX-License-Identifier: Apache-2.0
# `cpack -G DEB` in the build tree makes a .deb with binaries, plugins, the unit and the config.
set(CPACK_PACKAGE_NAME torsion)
set(CPACK_PACKAGE_VENDOR "torsion developers")
set(CPACK_PACKAGE_CONTACT "torsion developers <torsion@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS OFF)
set(CPACK_DEBIAN_PACKAGE_DEPENDS
    "libfftw3-double3, libfftw3-single3, libspdlog1.10, libsystemd0, libsndfile1, libmatio11, cyclonedds-tools | libddsc0debian")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_GENERATOR DEB)
include(CPack)
