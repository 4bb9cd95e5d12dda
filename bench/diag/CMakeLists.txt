# SPDX-License-Identifier: Apache-2.0
torsion_add_benchmark(bench_diag_chain SOURCES bench_chain.cpp LIBS torsion::diag PkgConfig::FFTW3 Eigen3::Eigen)
