// SPDX-License-Identifier: Apache-2.0
#include "diag/operating_state.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>

namespace torsion::diag {
namespace {

bool is_band_name(const std::string& s) noexcept {
  return !s.empty() && s.size() <= 32 && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-';
  });
}

// The first problem of a band set as (band index, message), or index -1 when there is none.
std::pair<int, std::string> first_problem(const std::vector<SpeedBand>& bands) {
  if (bands.size() > kMaxSpeedBands) return {0, "at most " + std::to_string(kMaxSpeedBands) + " speed bands"};
  for (std::size_t i = 0; i < bands.size(); ++i) {
    const SpeedBand& b = bands[i];
    const int at = static_cast<int>(i);
    if (!is_band_name(b.name)) return {at, "name: expected 1..32 characters of [A-Za-z0-9_-], got \"" + b.name + "\""};
    if (!(b.min_hz >= 0 && b.min_hz < b.max_hz && std::isfinite(b.max_hz)))
      return {at, "expected 0 <= min_hz < max_hz < infinity"};
    for (std::size_t j = 0; j < i; ++j) {
      if (bands[j].name == b.name) return {at, "duplicate band name \"" + b.name + "\""};
      if (b.min_hz < bands[j].max_hz && bands[j].min_hz < b.max_hz)
        return {at, "overlaps band \"" + bands[j].name + "\" (bands hold [min_hz, max_hz) and must not overlap)"};
    }
  }
  return {-1, ""};
}

}  // namespace

void parse_speed_bands(config::ObjectReader& r, std::vector<SpeedBand>& out) {
  const nlohmann::json* list = r.array("speed_bands");
  if (list == nullptr) return;
  out.assign(list->size(), SpeedBand{});
  for (std::size_t i = 0; i < list->size(); ++i) {
    config::ObjectReader b((*list)[i], r.pointer_of("speed_bands") + "/" + std::to_string(i), r.problems());
    b.required("name", out[i].name);
    b.required("min_hz", out[i].min_hz, config::Range::non_negative());
    b.required("max_hz", out[i].max_hz, config::Range::positive());
    b.finish();
  }
  if (const auto [at, why] = first_problem(out); at >= 0)
    r.problems().add(r.pointer_of("speed_bands") + "/" + std::to_string(at), why);
}

void check_speed_bands(const std::vector<SpeedBand>& bands) {
  if (const auto [at, why] = first_problem(bands); at >= 0)
    throw std::invalid_argument("diagnosis.speed_bands[" + std::to_string(at) + "]: " + why);
}

std::optional<std::size_t> band_of(const std::vector<SpeedBand>& bands, double speed_hz) noexcept {
  if (!std::isfinite(speed_hz)) return std::nullopt;
  if (bands.empty()) return 0;
  for (std::size_t i = 0; i < bands.size(); ++i)
    if (bands[i].holds(speed_hz)) return i;
  return std::nullopt;
}

}  // namespace torsion::diag
