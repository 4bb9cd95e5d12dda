// SPDX-License-Identifier: Apache-2.0
#pragma once
// Little-endian field access for the wire formats (internal to libcore/io).

#include <bit>
#include <cstdint>
#include <cstring>

namespace torsion::io::detail {

inline void put_u16(std::uint8_t* p, std::uint32_t v) noexcept {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
inline void put_u24(std::uint8_t* p, std::uint32_t v) noexcept {
  put_u16(p, v);
  p[2] = static_cast<std::uint8_t>(v >> 16);
}
inline void put_u32(std::uint8_t* p, std::uint32_t v) noexcept {
  put_u16(p, v);
  put_u16(p + 2, v >> 16);
}
inline void put_u64(std::uint8_t* p, std::uint64_t v) noexcept {
  put_u32(p, static_cast<std::uint32_t>(v));
  put_u32(p + 4, static_cast<std::uint32_t>(v >> 32));
}
inline std::uint32_t get_u16(const std::uint8_t* p) noexcept {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8;
}
inline std::uint32_t get_u24(const std::uint8_t* p) noexcept {
  return get_u16(p) | static_cast<std::uint32_t>(p[2]) << 16;
}
inline std::uint32_t get_u32(const std::uint8_t* p) noexcept { return get_u16(p) | get_u16(p + 2) << 16; }
inline std::uint64_t get_u64(const std::uint8_t* p) noexcept {
  return static_cast<std::uint64_t>(get_u32(p)) | static_cast<std::uint64_t>(get_u32(p + 4)) << 32;
}
inline void put_f32(std::uint8_t* p, float v) noexcept { put_u32(p, std::bit_cast<std::uint32_t>(v)); }
inline float get_f32(const std::uint8_t* p) noexcept { return std::bit_cast<float>(get_u32(p)); }

}  // namespace torsion::io::detail
