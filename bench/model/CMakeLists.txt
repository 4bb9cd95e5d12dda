# SPDX-License-Identifier: Apache-2.0
torsion_add_benchmark(bench_model SOURCES bench_model.cpp LIBS torsion::model)
