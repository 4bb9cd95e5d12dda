# SPDX-License-Identifier: Apache-2.0
torsion_add_benchmark(bench_io SOURCES bench_io.cpp LIBS torsion::io Threads::Threads)
