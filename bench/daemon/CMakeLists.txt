# SPDX-License-Identifier: Apache-2.0
# The daemon pipeline ingesting the simulator source at 10x the paper's edge rate.
torsion_add_benchmark(bench_daemon_ingest
  SOURCES bench_ingest.cpp
  LIBS torsiond_pipeline)
target_compile_definitions(bench_daemon_ingest PRIVATE
  TORSION_PLUGIN_BUILD_DIR="${TORSION_PLUGIN_BUILD_DIR}" TORSION_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(bench_daemon_ingest torsion-source-simulator)
