// SPDX-License-Identifier: Apache-2.0
#include "sim_output.hpp"

#include <sndfile.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <stdexcept>

namespace torsion::sim {

struct IasWriter::Impl {
  OutputFormat format = OutputFormat::csv;
  SNDFILE* snd = nullptr;
  std::FILE* csv = nullptr;
  double rate = 0;
  std::vector<float> buf;
  std::string path;
};

OutputFormat output_format(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".wav") return OutputFormat::wav;
  if (ext == ".csv") return OutputFormat::csv;
  throw std::invalid_argument("--out: '" + path + "' must end in .wav or .csv");
}

IasWriter::IasWriter(const std::string& path, double rate) : impl_(new Impl) {
  impl_->format = output_format(path);
  impl_->rate = rate;
  impl_->path = path;
  if (impl_->format == OutputFormat::wav) {
    if (std::abs(rate - std::round(rate)) > 1e-9) {
      delete impl_;
      throw std::invalid_argument("a WAV file needs an integer sample rate, got " + std::to_string(rate));
    }
    SF_INFO info{};
    info.samplerate = static_cast<int>(std::lround(rate));
    info.channels = 1;
    info.format = SF_FORMAT_WAV | SF_FORMAT_FLOAT;
    impl_->snd = sf_open(path.c_str(), SFM_WRITE, &info);
    if (impl_->snd == nullptr) {
      const std::string err = sf_strerror(nullptr);
      delete impl_;
      throw std::runtime_error("cannot write '" + path + "': " + err);
    }
  } else {
    impl_->csv = std::fopen(path.c_str(), "w");
    if (impl_->csv == nullptr) {
      delete impl_;
      throw std::runtime_error("cannot write '" + path + "'");
    }
    std::fprintf(impl_->csv, "t_s,speed_rad_s\n");
  }
}

IasWriter::~IasWriter() {
  close();
  delete impl_;
}

void IasWriter::write(const std::vector<model::CarrierSample>& s) {
  if (impl_->snd != nullptr) {
    impl_->buf.resize(s.size());
    for (std::size_t i = 0; i < s.size(); ++i) impl_->buf[i] = static_cast<float>(s[i].speed_rad_s);
    if (sf_write_float(impl_->snd, impl_->buf.data(), static_cast<sf_count_t>(s.size())) !=
        static_cast<sf_count_t>(s.size())) {
      throw std::runtime_error("write failed on '" + impl_->path + "'");
    }
  } else if (impl_->csv != nullptr) {
    for (const auto& x : s) std::fprintf(impl_->csv, "%.8f,%.10f\n", x.t_s, x.speed_rad_s);
    if (std::ferror(impl_->csv)) throw std::runtime_error("write failed on '" + impl_->path + "'");
  }
}

void IasWriter::close() {
  if (impl_->snd != nullptr) {
    sf_close(impl_->snd);
    impl_->snd = nullptr;
  }
  if (impl_->csv != nullptr) {
    std::fclose(impl_->csv);
    impl_->csv = nullptr;
  }
}

std::string sidecar_path(const std::string& signal_path) {
  std::filesystem::path p(signal_path);
  p.replace_extension(".json");
  return p.string();
}

nlohmann::json frequencies_json(const model::PlanetaryFrequencies& f, const model::GearboxConfig& c) {
  const auto& b = f.bearing;
  const auto fixed = model::fixed_axis_bearing_frequencies(c.bearing.geometry, 1.0);
  return {
      {"carrier_speed_rad_s", 2 * std::numbers::pi * f.carrier_hz},
      {"carrier_hz", f.carrier_hz},
      {"sun_hz", f.sun_hz},
      {"planet_absolute_hz", f.planet_abs_hz},
      {"outer_race_relative_to_carrier_hz", f.planet_rel_carrier_hz},
      {"mesh_hz", f.mesh_hz},
      {"carrier_frame",
       {{"cage_hz", b.cage_hz},
        {"bpfo_hz", b.bpfo_hz},
        {"bpfi_hz", b.bpfi_hz},
        {"ball_spin_hz", b.ball_spin_hz},
        {"bsf_hz", b.bsf_hz},
        {"outer_race_hz", b.outer_rel_hz}}},
      {"fixed_axis_orders",
       {{"comment", "ordinary bearing, inner race turning at 1 Hz, outer race still: multiply by the shaft speed"},
        {"cage", fixed.cage_hz},
        {"bpfo", fixed.bpfo_hz},
        {"bpfi", fixed.bpfi_hz},
        {"ball_spin", fixed.ball_spin_hz},
        {"bsf", fixed.bsf_hz}}},
      {"planets", c.planets},
      {"teeth", {{"sun", c.teeth.sun}, {"planet", c.teeth.planet}, {"ring", c.teeth.ring}}},
  };
}

nlohmann::json sidecar(const std::string& signal, double rate, const model::GearboxConfig& c,
                       const model::PlanetaryFrequencies& f, const std::string& note) {
  const auto& g = c.bearing.geometry;
  const auto& b = f.bearing;
  // eqs 32-39 in the carrier frame, for readers of the sidecar; analysis recomputes them.
  const nlohmann::json frequencies = {
      {"carrier_hz", f.carrier_hz},         {"outer_race_rel_carrier_hz", f.planet_rel_carrier_hz},
      {"cage_hz", b.cage_hz},               {"bpfo_hz", b.bpfo_hz},
      {"bpfi_hz", b.bpfi_hz},               {"ball_spin_hz", b.ball_spin_hz},
      {"bsf_hz", b.bsf_hz},                 {"mesh_hz", f.mesh_hz},
  };
  return {
      {"signal", signal},
      {"quantity", "angular_speed"},
      {"unit", "rad/s"},
      {"sample_rate_hz", rate},
      {"shaft_speed_hz", f.planet_rel_carrier_hz},
      {"rotating_race", "outer"},
      {"bearing",
       {{"rolling_elements", g.rolling_elements},
        {"element_diameter_m", g.element_diameter_m},
        {"pitch_diameter_m", g.pitch_diameter_m},
        {"contact_angle_deg", g.contact_angle_rad * 180 / std::numbers::pi},
        {"designation", "planet bearing of the paper (Table B2)"}}},
      {"gearbox",
       {{"sun_teeth", c.teeth.sun},
        {"planet_teeth", c.teeth.planet},
        {"ring_teeth", c.teeth.ring},
        {"planets", c.planets},
        {"carrier_speed_hz", f.carrier_hz}}},
      {"fault_frequencies_hz", frequencies},
      {"note", note},
  };
}

}  // namespace torsion::sim
