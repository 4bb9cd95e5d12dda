# SPDX-License-Identifier: Apache-2.0
# SocketCAN source. torsion_socketcan (static): the raw socket reader and writer, the frame
# conversion to the codec's io::CanFrame, the frame sinks (interface or candump log), option parsing
# and the Source class — shared by the plugin module, the simulator's CAN output, torsion-canplay
# and the vcan tests. The module itself only adds the entry point.
add_library(torsion_socketcan STATIC
  socket_can_reader.cpp socket_can_writer.cpp frame_convert.cpp frame_sink.cpp socketcan_options.cpp
  socketcan_source.cpp)
target_include_directories(torsion_socketcan PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(torsion_socketcan PUBLIC torsion_io torsion_source torsion_config PRIVATE torsion_warnings)
set_target_properties(torsion_socketcan PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

torsion_add_source_plugin(socketcan SOURCES plugin_entry.cpp LIBS torsion_socketcan)
