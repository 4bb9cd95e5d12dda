# SPDX-License-Identifier: Apache-2.0
# Helpers the tools share: figures through gnuplot.
add_library(torsion_tools_gnuplot STATIC gnuplot.cpp)
target_include_directories(torsion_tools_gnuplot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(torsion_tools_gnuplot PRIVATE torsion_warnings)
