# SPDX-License-Identifier: Apache-2.0
# DDS tests: each test uses its own domain and partition and the embedded loopback profile;
# scripts/test also runs them inside a private network namespace.
torsion_add_gtest(test_dds_config SOURCES test_dds_config.cpp LIBS torsiond_dds LABELS dds)
torsion_add_gtest(test_dds_roundtrip SOURCES test_dds_roundtrip.cpp LIBS torsiond_dds LABELS dds TIMEOUT 120)
torsion_add_gtest(test_torsion_sub SOURCES test_torsion_sub.cpp LIBS torsiond_dds LABELS dds TIMEOUT 120)
target_compile_definitions(test_torsion_sub PRIVATE TORSION_SUB_EXE="$<TARGET_FILE:torsion-sub>")
add_dependencies(test_torsion_sub torsion-sub)
torsion_add_gtest(test_dds_mapping SOURCES test_dds_mapping.cpp LIBS torsiond_dds LABELS dds)
torsion_add_gtest(test_dds_publisher SOURCES test_publisher.cpp LIBS torsiond_dds LABELS dds TIMEOUT 120)
torsion_add_gtest(test_dds_security SOURCES test_dds_security.cpp LIBS torsiond_dds LABELS dds TIMEOUT 120)
target_compile_definitions(test_dds_security PRIVATE TORSION_SUB_EXE="$<TARGET_FILE:torsion-sub>")
add_dependencies(test_dds_security torsion-sub)
# End to end: the daemon on the simulator plugin, torsion-sub as the dashboard.
torsion_add_gtest(test_dds_end_to_end SOURCES test_end_to_end.cpp LIBS torsiond_dds LABELS "dds;e2e" TIMEOUT 180)
target_compile_definitions(test_dds_end_to_end PRIVATE
  TORSION_SUB_EXE="$<TARGET_FILE:torsion-sub>" TORSIOND_EXE="$<TARGET_FILE:torsiond>")
add_dependencies(test_dds_end_to_end torsion-sub torsiond torsion-source-simulator)
# Issue 11: a baseline survives a restart with the fault present; re-teach and deletion teach in.
torsion_add_gtest(test_persistence_e2e SOURCES test_persistence_e2e.cpp LIBS torsiond_dds LABELS "dds;e2e" TIMEOUT 300)
target_compile_definitions(test_persistence_e2e PRIVATE
  TORSION_SUB_EXE="$<TARGET_FILE:torsion-sub>" TORSIOND_EXE="$<TARGET_FILE:torsiond>")
add_dependencies(test_persistence_e2e torsion-sub torsiond torsion-source-simulator)
