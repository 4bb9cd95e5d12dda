# SPDX-License-Identifier: Apache-2.0
# Run inside a private network namespace, like the tests:
#   unshare -n bash -c 'ip link set lo up; ./bench_dds_latency'
torsion_add_benchmark(bench_dds_latency SOURCES bench_dds_latency.cpp LIBS torsiond_dds)
