// SPDX-License-Identifier: Apache-2.0
#pragma once
// torsion-sim's files: the carrier IAS as float32 WAV or CSV, its JSON sidecar
// (docs/signal-metadata.md shape), and encoder edges as CSV.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "model/gearbox_simulator.hpp"

namespace torsion::sim {

// Streams samples to a .wav (float32, mono, libsndfile) or .csv ("t_s,speed_rad_s") file.
class IasWriter {
 public:
  IasWriter(const std::string& path, double sample_rate_hz);  // throws std::runtime_error
  ~IasWriter();
  IasWriter(const IasWriter&) = delete;
  IasWriter& operator=(const IasWriter&) = delete;
  void write(const std::vector<model::CarrierSample>& samples);
  void close();

 private:
  struct Impl;
  Impl* impl_;
};

enum class OutputFormat { wav, csv };
// From the extension (.wav / .csv, case-insensitive); throws std::invalid_argument otherwise.
OutputFormat output_format(const std::string& path);

// The sidecar of a simulated carrier IAS record.
nlohmann::json sidecar(const std::string& signal_file_name, double sample_rate_hz,
                       const model::GearboxConfig& config, const model::PlanetaryFrequencies& f,
                       const std::string& note);
// Every kinematic frequency (carrier frame and absolute) as JSON.
nlohmann::json frequencies_json(const model::PlanetaryFrequencies& f, const model::GearboxConfig& config);

std::string sidecar_path(const std::string& signal_path);  // extension replaced by .json

}  // namespace torsion::sim
