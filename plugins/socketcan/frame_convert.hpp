// SPDX-License-Identifier: Apache-2.0
#pragma once
// Conversion between the kernel's struct canfd_frame (SocketCAN) and io::CanFrame, the plain frame
// of the torsion wire format (libcore has no Linux headers). Pure; noexcept.

#include <linux/can.h>

#include "io/can_codec.hpp"

namespace torsion::plugins::socketcan {

// Kernel → codec. `is_fd` is what the read size said (CANFD_MTU); a classic frame's len is its
// DLC (0..8). Error and remote frames keep their nature in the flags (kCanError, kCanRtr) so the
// decoder can count them as not_data.
[[nodiscard]] io::CanFrame from_kernel(const canfd_frame& k, bool is_fd) noexcept;

// Codec → kernel. Returns false (and leaves `out` unspecified) for a frame the kernel would refuse:
// classic len > 8, FD len not a valid FD size, 11-bit id > 0x7FF, 29-bit id > 0x1FFFFFFF, FD remote.
// `is_fd` tells the caller to write CANFD_MTU bytes instead of CAN_MTU.
[[nodiscard]] bool to_kernel(const io::CanFrame& f, canfd_frame& out, bool& is_fd) noexcept;

}  // namespace torsion::plugins::socketcan
