# SPDX-License-Identifier: Apache-2.0
torsion_add_benchmark(bench_encoder SOURCES bench_encoder.cpp LIBS torsion::encoder)
