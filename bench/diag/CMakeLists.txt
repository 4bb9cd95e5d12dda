# SPDX-License-Identifier: Apache-2.0
torsion_add_benchmark(bench_diag_chain SOURCES bench_chain.cpp LIBS torsion::diag PkgConfig::FFTW3 Eigen3::Eigen)
# The detectability study (docs/detectability.md): a plain executable, not a Google Benchmark.
add_executable(torsion-detectability
  detectability/main.cpp detectability/options.cpp detectability/study.cpp detectability/grid.cpp
  detectability/worker.cpp detectability/statistics.cpp detectability/tally.cpp detectability/format.cpp
  detectability/run_cost.cpp detectability/report_text.cpp detectability/report_json.cpp
  detectability/windows_csv.cpp detectability/plot.cpp detectability/svg.cpp)
target_link_libraries(torsion-detectability PRIVATE torsion::diag torsion::model torsion::encoder CLI11::CLI11
                      nlohmann_json::nlohmann_json Threads::Threads torsion_warnings)
# An hour of a healthy gearbox through the daemon's path, counting alarms (docs/evaluation.md).
add_executable(torsion-false-alarms false_alarms.cpp)
target_link_libraries(torsion-false-alarms PRIVATE torsion::diag torsion::model torsion::encoder CLI11::CLI11
                      nlohmann_json::nlohmann_json torsion_warnings)
