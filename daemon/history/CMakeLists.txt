# SPDX-License-Identifier: Apache-2.0
# The trend history (docs/history.md): every analysed window's indicators in
# <state_dir>/history.sqlite (SQLite, WAL), data aging, and the read side torsion-trend uses.
#
# torsiond_history_config  the config section alone (HistoryConfig), for torsiond_config.
# torsiond_history         schema, writer thread, aging, reader.
add_library(torsiond_history_config STATIC history_config.cpp)
target_include_directories(torsiond_history_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(torsiond_history_config PUBLIC torsion::config PRIVATE torsion_warnings)

add_library(torsiond_history STATIC sqlite.cpp schema.cpp history_row.cpp aging.cpp history_writer.cpp
            history_reader.cpp)
target_include_directories(torsiond_history PUBLIC ${PROJECT_SOURCE_DIR})
# history_row.cpp reads the pipeline's AnalysisRecord (daemon/pipeline/result_ring.hpp, header only).
target_link_libraries(torsiond_history
  PUBLIC torsiond_history_config torsion_io torsion_diag Threads::Threads
  PRIVATE SQLite::SQLite3 spdlog::spdlog torsion_warnings)
