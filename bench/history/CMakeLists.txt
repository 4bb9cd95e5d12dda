# SPDX-License-Identifier: Apache-2.0
# The trend history under a month of windows (docs/history.md, "Load"): the real writer and aging,
# then torsion-trend's query path over the whole month.
torsion_add_benchmark(bench_history_month SOURCES bench_history_month.cpp LIBS torsiond_history)
