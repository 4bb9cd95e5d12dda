// SPDX-License-Identifier: Apache-2.0
// The module's one exported symbol: torsion_source_entry (source/source_api.h).
#include "socketcan/socketcan_source.hpp"

TORSION_SOURCE_PLUGIN(torsion::plugins::socketcan::SocketCanSource, "socketcan", "1.0",
                      "SocketCAN (classic + FD) frames in the torsion CAN wire format")
