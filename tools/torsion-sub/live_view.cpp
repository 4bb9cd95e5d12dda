// SPDX-License-Identifier: Apache-2.0
#include "live_view.hpp"

#include <algorithm>
#include <cmath>

namespace torsion::tools::sub {
namespace {

using nlohmann::json;

constexpr std::size_t kAlarmLines = 20;
constexpr auto kRedrawPeriod = std::chrono::milliseconds(100);

std::string fmt(const json& v, int precision = 3) {
  if (!v.is_number()) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", precision, v.get<double>());
  return buf;
}

std::string pad(std::string s, std::size_t width) {
  if (s.size() < width) s.append(width - s.size(), ' ');
  return s;
}

// The state padded to `width`, green when healthy, bold red for a fault.
std::string bold_state(const std::string& state, std::size_t width) {
  const std::string padded = pad(state, width);
  if (state == "healthy") return "\x1b[32m" + padded + "\x1b[0m";
  if (state == "unknown" || state.empty()) return padded;
  return "\x1b[1;31m" + padded + "\x1b[0m";
}

// The alarm level padded to `width`: yellow at alert, bold red at danger (issue 11's levels).
std::string bold_level(const std::string& level, std::size_t width) {
  const std::string padded = pad(level, width);
  if (level == "alert") return "\x1b[33m" + padded + "\x1b[0m";
  if (level == "danger") return "\x1b[1;31m" + padded + "\x1b[0m";
  return padded;
}

}  // namespace

std::string LiveView::key_of(const json& s) {
  std::string key = s.value("channel", s.value("node", std::string()));
  if (s.contains("kind")) key += "/" + s["kind"].get<std::string>();
  return key;
}

void LiveView::add(const json& sample) {
  ++received_;
  if (topic_ == "alarms") {
    alarms_.push_front(sample);
    if (alarms_.size() > kAlarmLines) alarms_.pop_back();
  } else {
    latest_[key_of(sample)] = sample;
  }
  const auto now = std::chrono::steady_clock::now();
  if (now - last_draw_ >= kRedrawPeriod) draw();
}

void LiveView::draw() {
  last_draw_ = std::chrono::steady_clock::now();
  std::string screen = "\x1b[H\x1b[2J";  // home, clear
  screen += "\x1b[1mtorsion-sub\x1b[0m  topic " + topic_ + "   samples " +
            std::to_string(received_) + "   (Ctrl-C to quit)\n\n";
  if (topic_ == "indicators") draw_indicators(screen);
  else if (topic_ == "spectra") draw_spectra(screen);
  else if (topic_ == "status") draw_status(screen);
  else draw_alarms(screen);
  std::fputs(screen.c_str(), out_);
  std::fflush(out_);
}

void LiveView::draw_indicators(std::string& screen) const {
  screen += pad("channel", 14) + pad("window", 8) + pad("carrier Hz", 11) + pad("rms", 9) +
            pad("crest", 7) + pad("K raw", 8) + pad("K lp", 8) + pad("K med", 8) +
            pad("diagnosis", 12) + pad("conf", 6) + pad("health", 12) + pad("level", 8) + "quality\n";
  for (const auto& [key, s] : latest_) {
    const std::string state = s["diagnosis"].value("state", std::string("?"));
    std::string flags;
    for (const auto& f : s["quality"]["flags"]) flags += f.get<std::string>() + " ";
    screen += pad(key, 14) + pad(std::to_string(s.value("window_index", 0ULL)), 8) +
              pad(fmt(s["carrier_speed_hz"]), 11) + pad(fmt(s["rms"], 4), 9) +
              pad(fmt(s["crest_factor"], 2), 7) + pad(fmt(s["kurtosis"]["raw"], 2), 8) +
              pad(fmt(s["kurtosis"]["lp"], 2), 8) + pad(fmt(s["kurtosis"]["med"], 2), 8) +
              bold_state(state, 12) + pad(fmt(s["diagnosis"]["confidence"], 2), 6) +
              bold_state(s.value("health", std::string("?")), 12) + bold_level(s.value("level", std::string("?")), 8) +
              (flags.empty() ? "ok" : flags) + "\n";
    for (const auto& f : s["families"]) {
      screen += "    " + pad(f.value("family", std::string()), 15) + "expected " +
                pad(fmt(f["expected_hz"], 2) + " Hz", 13) + "found " +
                pad(fmt(f["found_hz"], 2) + " Hz", 13) + "SNR " + pad(fmt(f["snr_db"], 1) + " dB", 10) +
                "harmonics " + std::to_string(f.value("harmonics_found", 0)) + "/" +
                std::to_string(f.value("harmonics", 0)) + (f.value("evaluated", true) ? "" : "  (not evaluated)") + "\n";
    }
  }
}

void LiveView::draw_spectra(std::string& screen) const {
  screen += pad("channel/kind", 24) + pad("window", 8) + pad("bins", 7) + pad("d order", 10) +
            pad("peak order", 12) + "peak\n";
  for (const auto& [key, s] : latest_) {
    const auto& m = s["magnitudes"];
    std::size_t peak = 0;
    double peak_value = -1.0;
    for (std::size_t i = 1; i < m.size(); ++i) {  // skip the DC bin
      if (m[i].is_number() && m[i].get<double>() > peak_value) { peak_value = m[i].get<double>(); peak = i; }
    }
    const double order = s.value("first_order", 0.0) + static_cast<double>(peak) * s.value("order_resolution", 0.0);
    screen += pad(key, 24) + pad(std::to_string(s.value("window_index", 0ULL)), 8) +
              pad(std::to_string(m.size()), 7) + pad(fmt(s["order_resolution"], 4), 10) +
              pad(fmt(json(order), 3), 12) + fmt(json(peak_value), 5) + "\n";
  }
}

void LiveView::draw_status(std::string& screen) const {
  for (const auto& [key, s] : latest_) {
    screen += "\x1b[1m" + key + "\x1b[0m  uptime " + fmt(s["uptime_s"], 0) + " s   published " +
              std::to_string(s.value("published", 0ULL)) + "   publish errors " +
              std::to_string(s.value("publish_errors", 0ULL)) + "\n";
    screen += "  " + pad("source", 14) + pad("plugin", 14) + pad("state", 10) + pad("rate Hz", 12) +
              pad("gaps", 8) + "drops\n";
    for (const auto& x : s["sources"]) {
      screen += "  " + pad(x.value("name", std::string()), 14) + pad(x.value("plugin", std::string()), 14) +
                pad(x.value("state", std::string()), 10) + pad(fmt(x["input_rate_hz"], 1), 12) +
                pad(std::to_string(x.value("gaps", 0ULL)), 8) + x["drops"].dump() + "\n";
    }
    screen += "  " + pad("channel", 14) + pad("diagnosis", 12) + pad("state", 10) + pad("rate Hz", 12) +
              pad("ring", 7) + pad("windows", 9) + pad("skipped", 9) + pad("lat ms", 8) +
              pad("max ms", 8) + "drops\n";
    for (const auto& x : s["channels"]) {
      screen += "  " + pad(x.value("name", std::string()), 14) +
                bold_state(x.value("diagnosis", std::string()), 12) +
                pad(x.value("state", std::string()), 10) + pad(fmt(x["input_rate_hz"], 1), 12) +
                pad(fmt(json(100.0 * x.value("ring_fill", 0.0)), 0) + "%", 7) +
                pad(std::to_string(x.value("windows", 0ULL)), 9) +
                pad(std::to_string(x.value("windows_skipped", 0ULL)), 9) +
                pad(fmt(x["latency_last_ms"], 2), 8) + pad(fmt(x["latency_max_ms"], 2), 8) +
                x["drops"].dump() + "\n";
    }
    screen += "\n";
  }
}

void LiveView::draw_alarms(std::string& screen) const {
  screen += pad("channel", 14) + pad("#", 6) + pad("window", 8) + pad("severity", 10) +
            pad("change", 26) + pad("level", 18) + pad("conf", 6) + "message\n";
  for (const auto& s : alarms_) {
    screen += pad(s.value("channel", std::string()), 14) + pad(std::to_string(s.value("alarm_index", 0ULL)), 6) +
              pad(std::to_string(s.value("window_index", 0ULL)), 8) +
              pad(s.value("severity", std::string()), 10) +
              pad(s.value("previous", std::string()) + " -> " + s.value("state", std::string()), 26) +
              pad(s.value("previous_level", std::string()) + " -> " + s.value("level", std::string()), 18) +
              pad(fmt(s["confidence"], 2), 6) + s.value("message", std::string()) + "\n";
  }
}

}  // namespace torsion::tools::sub
