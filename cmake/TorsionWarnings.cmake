# SPDX-License-Identifier: Apache-2.0
# One interface target carries the project's warning flags; every torsion target links it.
# -Wnull-dereference is left out: GCC 12 at -O2 reports false positives inside CLI11's headers.
add_library(torsion_warnings INTERFACE)
target_compile_options(torsion_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast
                            -Wcast-align -Woverloaded-virtual>
  $<$<COMPILE_LANGUAGE:C>:-Wall -Wextra>
  $<$<BOOL:${TORSION_WERROR}>:-Werror>)
