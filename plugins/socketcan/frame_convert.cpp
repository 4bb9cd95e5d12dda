// SPDX-License-Identifier: Apache-2.0
#include "socketcan/frame_convert.hpp"

#include <cstring>

namespace torsion::plugins::socketcan {

io::CanFrame from_kernel(const canfd_frame& k, bool is_fd) noexcept {
  io::CanFrame f;
  const bool extended = (k.can_id & CAN_EFF_FLAG) != 0;
  f.id = k.can_id & (extended ? CAN_EFF_MASK : CAN_SFF_MASK);
  std::uint8_t flags = 0;
  if (extended) flags |= io::kCanExtended;
  if ((k.can_id & CAN_RTR_FLAG) != 0) flags |= io::kCanRtr;
  if ((k.can_id & CAN_ERR_FLAG) != 0) {
    flags |= io::kCanError;
    f.id = k.can_id & CAN_ERR_MASK;
  }
  if (is_fd) {
    flags |= io::kCanFd;
    if ((k.flags & CANFD_BRS) != 0) flags |= io::kCanBrs;
  }
  f.flags = flags;
  const std::size_t max = is_fd ? CANFD_MAX_DLEN : CAN_MAX_DLEN;
  f.len = static_cast<std::uint8_t>(k.len > max ? max : k.len);
  std::memcpy(f.data, k.data, f.len);
  return f;
}

bool to_kernel(const io::CanFrame& f, canfd_frame& out, bool& is_fd) noexcept {
  out = canfd_frame{};
  is_fd = (f.flags & io::kCanFd) != 0;
  const bool extended = (f.flags & io::kCanExtended) != 0;
  if (extended ? f.id > CAN_EFF_MASK : f.id > CAN_SFF_MASK) return false;
  if (is_fd ? !io::can_fd_length_valid(f.len) : f.len > CAN_MAX_DLEN) return false;
  if (is_fd && (f.flags & io::kCanRtr) != 0) return false;  // CAN FD has no remote frames
  out.can_id = f.id;
  if (extended) out.can_id |= CAN_EFF_FLAG;
  if ((f.flags & io::kCanRtr) != 0) out.can_id |= CAN_RTR_FLAG;
  if ((f.flags & io::kCanError) != 0) out.can_id |= CAN_ERR_FLAG;
  out.len = f.len;
  if (is_fd && (f.flags & io::kCanBrs) != 0) out.flags = CANFD_BRS;
  std::memcpy(out.data, f.data, f.len);
  return true;
}

}  // namespace torsion::plugins::socketcan
