// SPDX-License-Identifier: Apache-2.0
#include "model/fault_schedule.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string_view>

namespace torsion::model {

namespace {

using config::ObjectReader;
using config::Range;

enum class EntryKind { invalid, inner, outer, ball, slip };

constexpr double kMmPerM = 1e3;
constexpr double kSPerH = 3600.0;

constexpr std::string_view kSpallKeys[] = {"depth_mm", "length_mm", "growth_mm_per_h",
                                           "taper",    "angle_deg", "ball"};
constexpr std::string_view kSlipKeys[] = {"model", "amplitude_rad", "correlation_time_s", "update_hz",
                                          "planets"};

// Keys of the other family: refused with a message that says why, not as merely "unknown".
template <std::size_t N>
void refuse_keys(ObjectReader& e, const std::string_view (&keys)[N], const std::string& why) {
  for (std::string_view k : keys) {
    if (e.raw(k) != nullptr) e.report(k, why);
  }
}

// A key in user units: out (SI) = value / per_si. Absent: out unchanged (the defaults stay exact).
void read_scaled(ObjectReader& e, std::string_view key, double& out, Range range, double per_si) {
  if (!e.has(key)) return;
  double v = out * per_si;
  e.optional(key, v, range);
  out = v / per_si;
}

void read_spall_entry(ObjectReader& e, EntryKind kind, SpallConfig& s) {
  const FaultKind fk = kind == EntryKind::inner   ? FaultKind::inner_race
                       : kind == EntryKind::outer ? FaultKind::outer_race
                                                  : FaultKind::ball;
  s = default_spall(fk, 1);
  refuse_keys(e, kSlipKeys, "a key of slip entries; this entry is a spall");
  e.optional("planet", s.planet, Range::at_least(1));
  if (kind == EntryKind::ball) {
    e.optional("ball", s.ball, Range::at_least(1));
  } else if (e.raw("ball") != nullptr) {
    e.report("ball", "only a ball spall (kind \"ball\") names a ball");
  }
  e.optional("onset_s", s.onset_s, Range::non_negative());
  read_scaled(e, "depth_mm", s.depth_m, Range::positive(), kMmPerM);
  read_scaled(e, "length_mm", s.length_m, Range::positive(), kMmPerM);
  read_scaled(e, "growth_mm_per_h", s.growth_m_per_s, Range::non_negative(), kMmPerM * kSPerH);
  e.optional("taper", s.taper, Range::closed(0.0, 1.0));
  read_spall_angle(e, s.angle_rad);
}

void read_slip_planets(ObjectReader& e, SlipConfig& s) {
  if (e.has("planet") && e.has("planets")) {
    e.report("planets", "give \"planet\" (one) or \"planets\" (a list), not both");
    (void)e.raw("planet");
    (void)e.raw("planets");
    return;
  }
  s.planets.clear();
  if (e.has("planet")) {
    int p = 1;
    e.optional("planet", p, Range::at_least(1));
    s.planets.push_back(p);
  } else if (const auto* a = e.array("planets")) {
    for (std::size_t i = 0; i < a->size(); ++i) {
      const auto& v = (*a)[i];
      if (!v.is_number_integer() || v.get<std::int64_t>() < 1) {
        e.problems().add(e.pointer_of("planets") + "/" + std::to_string(i),
                         "expected a 1-based planet index, got " + config::describe_value(v));
      } else {
        s.planets.push_back(v.get<int>());
      }
    }
  }
}

void read_slip_entry(ObjectReader& e, SlipConfig& s) {
  s = SlipConfig{};
  s.model = SlipModel::jitter;
  refuse_keys(e, kSpallKeys, "a key of spall entries; slip has no depth, length or ball");
  read_slip_planets(e, s);
  e.optional_enum("model", s.model, {{"jitter", SlipModel::jitter}, {"memory", SlipModel::memory}});
  e.optional("amplitude_rad", s.amplitude_rad, Range::non_negative());
  e.optional("correlation_time_s", s.correlation_time_s, Range::positive());
  e.optional("update_hz", s.update_hz, Range::positive());
  e.optional("onset_s", s.onset_s, Range::non_negative());
}

void read_entry(const nlohmann::json& v, const std::string& at, config::Problems& problems,
                FaultSchedule& out) {
  ObjectReader e(v, at, problems);
  if (!e.valid()) return;
  EntryKind kind = EntryKind::invalid;
  e.required_enum("kind", kind,
                  {{"inner", EntryKind::inner},
                   {"inner_race", EntryKind::inner},
                   {"outer", EntryKind::outer},
                   {"outer_race", EntryKind::outer},
                   {"ball", EntryKind::ball},
                   {"slip", EntryKind::slip}});
  if (kind == EntryKind::invalid) return;  // its other keys cannot be judged
  if (kind == EntryKind::slip) {
    if (!out.slip_pointer.empty()) {
      e.report("kind", "a second slip entry (the first is " + out.slip_pointer +
                           "): one slip entry gives every slipping planet in \"planets\"");
      return;
    }
    read_slip_entry(e, out.faults.slip);
    out.slip_pointer = at;
  } else {
    SpallConfig s;
    read_spall_entry(e, kind, s);
    out.faults.spalls.push_back(s);
    out.spall_pointers.push_back(at);
  }
  e.finish();
}

// "/faults/spalls/3/depth_m" → (3, "/depth_m"); false for pointers not under a spall.
bool split_spall_pointer(const std::string& p, std::size_t& index, std::string& rest) {
  constexpr std::string_view kPrefix = "/faults/spalls/";
  if (p.rfind(kPrefix, 0) != 0) return false;
  const std::size_t end = p.find('/', kPrefix.size());
  const std::string digits =
      p.substr(kPrefix.size(), end == std::string::npos ? std::string::npos : end - kPrefix.size());
  if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos) return false;
  index = static_cast<std::size_t>(std::stoul(digits));
  rest = end == std::string::npos ? "" : p.substr(end);
  return true;
}

// The gearbox file's SI keys as the schedule spells them.
std::string schedule_key(const std::string& rest) {
  if (rest == "/depth_m") return "/depth_mm";
  if (rest == "/length_m") return "/length_mm";
  if (rest == "/growth_m_per_h") return "/growth_mm_per_h";
  return rest;
}

const char* entry_kind(FaultKind k) {
  switch (k) {
    case FaultKind::inner_race:
      return "inner";
    case FaultKind::outer_race:
      return "outer";
    case FaultKind::ball:
      return "ball";
  }
  return "?";
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

void parse_fault_schedule(const nlohmann::json& value, const std::string& pointer, config::Problems& problems,
                          FaultSchedule& out) {
  out = FaultSchedule{};
  if (!value.is_array()) {
    problems.add(pointer,
                 "expected an array of faults (e.g. [{\"kind\": \"inner\", \"onset_s\": 60}]), got " +
                     config::describe_value(value));
    return;
  }
  for (std::size_t i = 0; i < value.size(); ++i)
    read_entry(value[i], pointer + "/" + std::to_string(i), problems, out);
}

void check_fault_schedule(const GearboxConfig& gearbox, const FaultSchedule& schedule,
                          config::Problems& problems) {
  GearboxConfig g = gearbox;
  g.faults = schedule.faults;
  config::Problems all;
  validate_gearbox_config(g, all);
  for (const auto& x : all.list()) {
    std::size_t i = 0;
    std::string rest;
    if (split_spall_pointer(x.pointer, i, rest) && i < schedule.spall_pointers.size()) {
      problems.add(schedule.spall_pointers[i] + schedule_key(rest), x.message);
    } else if (x.pointer.rfind("/faults/slip/planets/", 0) == 0 && !schedule.slip_pointer.empty()) {
      const bool one = schedule.faults.slip.planets.size() == 1;
      problems.add(
          schedule.slip_pointer + (one ? "/planet" : x.pointer.substr(std::string("/faults/slip").size())),
          x.message);
    } else if (x.pointer == "/faults/slip/onset_s" && !schedule.slip_pointer.empty()) {
      problems.add(schedule.slip_pointer + "/onset_s", x.message);
    }
    // Anything else concerns the gearbox itself, whose own file reported it.
  }
}

FaultSchedule load_fault_schedule(const std::string& path) {
  config::Problems problems;
  const auto doc = config::load_document(path, problems);
  FaultSchedule out;
  if (problems.empty()) {
    if (doc.is_object()) {
      ObjectReader r(doc, "", problems);
      if (const auto* a = r.array("faults", true))
        parse_fault_schedule(*a, r.pointer_of("faults"), problems, out);
      r.finish();
    } else {
      parse_fault_schedule(doc, "", problems, out);
    }
  }
  problems.throw_if_any(path);
  return out;
}

nlohmann::json fault_schedule_json(const FaultConfig& f) {
  auto out = nlohmann::json::array();
  for (const auto& s : f.spalls) {
    nlohmann::json e = {{"kind", entry_kind(s.kind)},
                        {"planet", s.planet},
                        {"onset_s", s.onset_s},
                        {"depth_mm", s.depth_m * kMmPerM},
                        {"growth_mm_per_h", s.growth_m_per_s * kMmPerM * kSPerH},
                        {"length_mm", s.length_m * kMmPerM},
                        {"taper", s.taper}};
    if (s.kind == FaultKind::ball) e["ball"] = s.ball;
    if (s.angle_rad) e["angle_deg"] = *s.angle_rad * 180.0 / std::numbers::pi;
    out.push_back(std::move(e));
  }
  const auto& sl = f.slip;
  if (sl.model != SlipModel::none) {
    nlohmann::json e = {{"kind", "slip"},
                        {"model", sl.model == SlipModel::memory ? "memory" : "jitter"},
                        {"onset_s", sl.onset_s},
                        {"amplitude_rad", sl.amplitude_rad},
                        {"correlation_time_s", sl.correlation_time_s},
                        {"update_hz", sl.update_hz}};
    if (sl.planets.size() == 1) e["planet"] = sl.planets.front();
    if (sl.planets.size() > 1) e["planets"] = sl.planets;
    out.push_back(std::move(e));
  }
  return out;
}

std::string describe_faults(const FaultConfig& f) {
  std::string d;
  auto sep = [&] { return d.empty() ? "" : "; "; };
  for (const auto& s : f.spalls) {
    d += sep() + std::string(to_string(s.kind)) + " spall on planet " + std::to_string(s.planet);
    if (s.kind == FaultKind::ball) d += " ball " + std::to_string(s.ball);
    d += " from t = " + number(s.onset_s) + " s (" + number(s.depth_m * kMmPerM) + " mm deep";
    if (s.growth_m_per_s > 0) d += ", growing " + number(s.growth_m_per_s * kMmPerM * kSPerH) + " mm/h";
    d += ", " + number(s.length_m * kMmPerM) + " mm long)";
  }
  if (f.slip.model != SlipModel::none) {
    std::string planets = "every planet";
    if (!f.slip.planets.empty()) {
      planets = f.slip.planets.size() == 1 ? "planet " : "planets ";
      for (std::size_t i = 0; i < f.slip.planets.size(); ++i)
        planets += (i ? "," : "") + std::to_string(f.slip.planets[i]);
    }
    d += sep() + std::string(f.slip.model == SlipModel::memory ? "memory" : "jitter") + " slip on " +
         planets + " from t = " + number(f.slip.onset_s) + " s";
  }
  return d.empty() ? "none" : d;
}

}  // namespace torsion::model
