# SPDX-License-Identifier: Apache-2.0
torsion_add_benchmark(bench_dsp SOURCES bench_dsp.cpp baseline.cpp LIBS torsion::dsp)
