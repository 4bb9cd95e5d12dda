// SPDX-License-Identifier: Apache-2.0
// A module built against a different ABI: its table claims version 999. The loader must refuse it
// before calling anything in the table (every pointer here would crash).
#include "source/source_api.h"

extern "C" TORSION_SOURCE_EXPORT const torsion_source_api* torsion_source_entry(uint32_t /*host_abi_version*/) {
  static const torsion_source_api table{999U, sizeof(torsion_source_api), "test_bad_abi", "0", "wrong ABI",
                                        nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr};
  return &table;
}
