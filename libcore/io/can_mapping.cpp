// SPDX-License-Identifier: Apache-2.0
// CAN channel mapping: config parsing and FD length helpers.
#include <charconv>
#include <set>
#include <string>
#include <utility>

#include "io/can_codec.hpp"

namespace torsion::io {
namespace {

constexpr std::uint32_t kMaxStandardId = 0x7FF;
constexpr std::uint32_t kMaxExtendedId = 0x1FFFFFFF;
constexpr std::uint8_t kFdLengths[] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64};

// A CAN id from a number or a "0x…" / decimal string.
bool read_can_id(config::ObjectReader& r, std::uint32_t& out) {
  const nlohmann::json* v = r.raw("id");
  if (v == nullptr) {
    r.report_here("missing required key \"id\"");
    return false;
  }
  std::uint64_t value = 0;
  if (v->is_number_unsigned() || (v->is_number_integer() && v->get<std::int64_t>() >= 0)) {
    value = v->get<std::uint64_t>();
  } else if (v->is_string()) {
    const std::string s = v->get<std::string>();
    const bool hex = s.size() > 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X');
    const char* first = s.data() + (hex ? 2 : 0);
    const char* last = s.data() + s.size();
    const auto res = std::from_chars(first, last, value, hex ? 16 : 10);
    if (res.ec != std::errc{} || res.ptr != last || first == last) {
      r.report("id", "expected a CAN id (integer or \"0x…\" string), got \"" + s + "\"");
      return false;
    }
  } else {
    r.report("id", "expected a CAN id (integer or \"0x…\" string), got " + config::describe_value(*v));
    return false;
  }
  if (value > kMaxExtendedId) {
    r.report("id", "CAN id " + std::to_string(value) + " exceeds 29 bits");
    return false;
  }
  out = static_cast<std::uint32_t>(value);
  return true;
}

}  // namespace

void parse_can_mapping(config::ObjectReader& r, CanMapping& out) {
  out.channels.clear();
  const nlohmann::json* list = r.array("channels", true);
  std::set<std::pair<std::uint32_t, bool>> ids;
  std::set<std::uint16_t> channels;
  if (list != nullptr) {
    if (list->empty()) r.report("channels", "at least one channel mapping is needed");
    for (std::size_t i = 0; i < list->size(); ++i) {
      config::ObjectReader e((*list)[i], r.pointer_of("channels") + "/" + std::to_string(i), r.problems());
      CanChannelMap m;
      const bool id_ok = read_can_id(e, m.can_id);
      e.optional("extended", m.extended);
      int channel = 0;
      e.required("channel", channel, config::Range::closed(0, 65535));
      m.channel = static_cast<std::uint16_t>(channel);
      e.optional_enum("payload", m.payload,
                      {{"ticks", CanPayload::ticks}, {"ias_f32", CanPayload::ias_f32}, {"ias_i16", CanPayload::ias_i16}});
      e.optional("fd", m.fd);
      e.optional("brs", m.brs);
      e.optional("scale_rad_s", m.scale_rad_s, config::Range::positive());
      e.optional("offset_rad_s", m.offset_rad_s);
      if (id_ok && !m.extended && m.can_id > kMaxStandardId)
        e.report("id", "standard (11-bit) CAN id must be <= 0x7FF; set \"extended\": true for 29-bit ids");
      if (m.brs && !m.fd) e.report("brs", "bit-rate switch needs \"fd\": true");
      if (id_ok && !ids.insert({m.can_id, m.extended}).second) e.report("id", "CAN id mapped twice");
      if (!channels.insert(m.channel).second) e.report("channel", "channel mapped twice");
      e.finish();
      out.channels.push_back(m);
    }
  }
  r.finish();
}

std::uint8_t can_fd_length_for(std::size_t n) noexcept {
  for (std::uint8_t l : kFdLengths)
    if (l >= n) return l;
  return 64;
}

bool can_fd_length_valid(std::size_t len) noexcept {
  for (std::uint8_t l : kFdLengths)
    if (l == len) return true;
  return false;
}

std::string_view to_string(CanReject r) noexcept {
  switch (r) {
    case CanReject::unknown_id: return "unknown_id";
    case CanReject::not_data: return "not_data";
    case CanReject::bad_length: return "bad_length";
    case CanReject::bad_header: return "bad_header";
    case CanReject::impossible_count: return "impossible_count";
    case CanReject::sequence_stale: return "sequence_stale";
  }
  return "unknown";
}

std::uint64_t CanDecodeStats::rejected_total() const noexcept {
  std::uint64_t t = 0;
  for (std::uint64_t v : rejected) t += v;
  return t;
}

}  // namespace torsion::io
