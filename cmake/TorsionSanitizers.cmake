# SPDX-License-Identifier: Apache-2.0
# TORSION_SANITIZE=address,undefined  or  thread. Applied to everything the project builds.
if(TORSION_SANITIZE)
  if(TORSION_SANITIZE MATCHES "thread" AND TORSION_SANITIZE MATCHES "address")
    message(FATAL_ERROR "TORSION_SANITIZE: thread cannot be combined with address")
  endif()
  add_compile_options(-fsanitize=${TORSION_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${TORSION_SANITIZE})
  message(STATUS "torsion: sanitizers ${TORSION_SANITIZE}")
endif()
