// SPDX-License-Identifier: Apache-2.0
// torsion-detectability: what the run cost and where it ran, and the encoder figures it reports.

#include <cmath>
#include <ctime>
#include <fstream>
#include <numbers>

#include "encoder/encoder_config.hpp"
#include "report.hpp"

namespace torsion::detectability {

double process_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::string cpu_model() {
  std::ifstream f("/proc/cpuinfo");
  std::string line;
  while (std::getline(f, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto p = line.find(':');
      if (p != std::string::npos) return line.substr(p + 2);
    }
  }
  return "unknown";
}

EncoderFigures encoder_figures(const Study& s, const EncoderCase& e) {
  const double w0 = 2 * std::numbers::pi * s.carrier_hz;
  EncoderFigures f;
  f.f_line_hz = s.carrier_hz * e.lines;
  f.window_s = static_cast<double>(e.window) / f.f_line_hz;
  f.ticks_per_line = e.counter_hz / f.f_line_hz;
  f.eq41_min_counter_clock_hz = encoder::minimum_counter_clock_hz(e.lines, s.carrier_hz, 20.0, 0.5);
  f.quantisation_step_rad_s = encoder::quantisation_bound_rad_s(w0, e.lines, e.counter_hz);
  f.jitter_noise_rms_rad_s = std::sqrt(2.0) * e.jitter_s * w0 * f.f_line_hz;
  return f;
}

}  // namespace torsion::detectability
