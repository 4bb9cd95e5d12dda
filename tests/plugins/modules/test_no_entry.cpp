// SPDX-License-Identifier: Apache-2.0
// A shared module that is not a torsion plugin: it has no torsion_source_entry.
extern "C" __attribute__((visibility("default"))) int not_a_plugin() { return 42; }
