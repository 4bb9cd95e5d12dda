// SPDX-License-Identifier: Apache-2.0
#include "time_arg.hpp"

#include <charconv>
#include <cstdio>
#include <ctime>
#include <optional>
#include <stdexcept>

namespace torsion::tools::trend {
namespace {

constexpr std::int64_t kSecondNs = 1'000'000'000;

[[noreturn]] void bad(std::string_view text) {
  throw std::invalid_argument("\"" + std::string(text) +
                              "\" is not a time: expected ISO-8601 (2026-12-18, 2026-12-18T16:10:05[.250][Z|+01:00]; "
                              "no zone is UTC), now, or a relative time such as -90s, -30m, -2h, -7d, -1w");
}

// Reads exactly `digits` digits at `pos`.
std::optional<int> digits_at(std::string_view s, std::size_t& pos, std::size_t digits) {
  if (pos + digits > s.size()) return std::nullopt;
  int v = 0;
  for (std::size_t i = 0; i < digits; ++i) {
    const char c = s[pos + i];
    if (c < '0' || c > '9') return std::nullopt;
    v = v * 10 + (c - '0');
  }
  pos += digits;
  return v;
}

bool expect(std::string_view s, std::size_t& pos, char c) {
  if (pos >= s.size() || s[pos] != c) return false;
  ++pos;
  return true;
}

std::optional<std::int64_t> relative(std::string_view s, std::int64_t now_ns) {
  if (s == "now") return now_ns;
  if (s.size() < 3 || s[0] != '-') return std::nullopt;
  std::int64_t n = 0;
  const auto [end, ec] = std::from_chars(s.data() + 1, s.data() + s.size() - 1, n);
  if (ec != std::errc() || end != s.data() + s.size() - 1 || n < 0) return std::nullopt;
  std::int64_t unit = 0;
  switch (s.back()) {
    case 's': unit = 1; break;
    case 'm': unit = 60; break;
    case 'h': unit = 3600; break;
    case 'd': unit = 86400; break;
    case 'w': unit = 7 * 86400; break;
    default: return std::nullopt;
  }
  if (n > 100LL * 365 * 86400 / unit) return std::nullopt;  // more than a century back
  return now_ns - n * unit * kSecondNs;
}

// Fraction after the seconds: up to 9 digits, in ns.
std::int64_t fraction_ns(std::string_view s, std::size_t& pos) {
  std::int64_t ns = 0, scale = 100'000'000;
  std::size_t n = 0;
  while (pos < s.size() && s[pos] >= '0' && s[pos] <= '9') {
    if (n++ < 9) {  // finer than a nanosecond: ignored
      ns += (s[pos] - '0') * scale;
      scale /= 10;
    }
    ++pos;
  }
  if (n == 0) bad(s);
  return ns;
}

// Z, ±HH:MM, ±HHMM or nothing (UTC): the zone's offset east of UTC, in seconds.
std::int64_t zone_offset_s(std::string_view s, std::size_t& pos) {
  if (pos == s.size()) return 0;
  if (s[pos] == 'Z' && pos + 1 == s.size()) {
    ++pos;
    return 0;
  }
  if (s[pos] != '+' && s[pos] != '-') bad(s);
  const int sign = s[pos++] == '-' ? -1 : 1;
  const auto hh = digits_at(s, pos, 2);
  (void)expect(s, pos, ':');
  const auto mm = digits_at(s, pos, 2);
  if (!hh || !mm || *hh > 23 || *mm > 59 || pos != s.size()) bad(s);
  return sign * (*hh * 3600 + *mm * 60);
}

std::int64_t iso(std::string_view s) {
  std::size_t pos = 0;
  std::tm tm{};
  const auto y = digits_at(s, pos, 4);
  const bool dash1 = expect(s, pos, '-');
  const auto mo = digits_at(s, pos, 2);
  const bool dash2 = expect(s, pos, '-');
  const auto d = digits_at(s, pos, 2);
  if (!y || !mo || !d || !dash1 || !dash2 || *mo < 1 || *mo > 12 || *d < 1 || *d > 31) bad(s);
  tm.tm_year = *y - 1900;
  tm.tm_mon = *mo - 1;
  tm.tm_mday = *d;
  std::int64_t frac = 0;
  if (pos < s.size() && (s[pos] == 'T' || s[pos] == ' ')) {
    ++pos;
    const auto h = digits_at(s, pos, 2);
    const bool colon = expect(s, pos, ':');
    const auto mi = digits_at(s, pos, 2);
    if (!h || !mi || !colon || *h > 23 || *mi > 59) bad(s);
    tm.tm_hour = *h;
    tm.tm_min = *mi;
    if (expect(s, pos, ':')) {
      const auto sec = digits_at(s, pos, 2);
      if (!sec || *sec > 60) bad(s);
      tm.tm_sec = *sec;
      if (expect(s, pos, '.')) frac = fraction_ns(s, pos);
    }
  }
  const std::int64_t offset = zone_offset_s(s, pos);
  if (pos != s.size()) bad(s);
  const int day = tm.tm_mday;
  const std::time_t t = timegm(&tm);
  if (tm.tm_mday != day) bad(s);  // 2026-02-30, normalised into March
  return (static_cast<std::int64_t>(t) - offset) * kSecondNs + frac;
}

}  // namespace

std::int64_t parse_time(std::string_view text, std::int64_t now_ns) {
  if (const auto r = relative(text, now_ns)) return *r;
  return iso(text);
}

std::string format_time(std::int64_t t_ns) {
  std::int64_t s = t_ns / kSecondNs, ns = t_ns % kSecondNs;
  if (ns < 0) {
    ns += kSecondNs;
    --s;
  }
  const std::time_t tt = static_cast<std::time_t>(s);
  std::tm tm{};
  gmtime_r(&tt, &tm);
  char out[64];
  std::snprintf(out, sizeof out, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday,
                tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<int>(ns / 1'000'000));
  return out;
}

std::int64_t realtime_now_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * kSecondNs + ts.tv_nsec;
}

}  // namespace torsion::tools::trend
