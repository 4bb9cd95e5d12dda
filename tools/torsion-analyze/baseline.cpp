// SPDX-License-Identifier: Apache-2.0
#include "baseline.hpp"

#include "config/json_reader.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

namespace torsion::analyze {

namespace {

constexpr const char* kKinds[diag::kFaultKinds] = {"inner_race", "outer_race", "ball"};

nlohmann::json read_json(const std::string& path) {
  config::Problems problems;
  nlohmann::json doc = config::load_document(path, problems);  // depth-limited, never throws
  if (!problems.empty()) throw BaselineError(path + ": " + problems.list()[0].message);
  return doc;
}

// Numbers agree within 0.1 %: a sidecar's measured speed differs from run to run in its last digits,
// and a real change of operating point is far larger.
bool same(const nlohmann::json& a, const nlohmann::json& b) {
  if (a.is_number() && b.is_number()) {
    const double x = a.get<double>(), y = b.get<double>();
    return std::abs(x - y) <= 1e-3 * std::max(std::abs(x), std::abs(y));
  }
  return a == b;
}

// The first key whose values differ between two objects, for the refusal message.
std::string first_difference(const nlohmann::json& saved, const nlohmann::json& now, const std::string& prefix) {
  for (auto it = now.begin(); it != now.end(); ++it) {
    const std::string key = prefix + "/" + it.key();
    if (!saved.contains(it.key())) return key + " (absent in the baseline)";
    const auto& s = saved.at(it.key());
    if (it->is_object() && s.is_object()) {
      const std::string d = first_difference(s, *it, key);
      if (!d.empty()) return d;
    } else if (!same(s, *it)) {
      return key + " (baseline " + s.dump() + ", now " + it->dump() + ")";
    }
  }
  return "";
}

}  // namespace

bool is_saved_baseline(const std::string& path) {
  std::ifstream in(path);
  if (!in) return false;
  const int first = in.peek();
  if (first != '{' && first != ' ' && first != '\n' && first != '\t' && first != '\r') return false;
  in.close();
  config::Problems problems;
  const nlohmann::json j = config::load_document(path, problems);
  return problems.empty() && j.is_object() && j.contains("torsion_baseline");
}

Baseline load_baseline(const std::string& path, const nlohmann::ordered_json& machine,
                       const nlohmann::ordered_json& chain) {
  const nlohmann::json doc = read_json(path);
  if (!doc.is_object() || !doc.contains("torsion_baseline") || !doc.at("torsion_baseline").is_object())
    throw BaselineError(path + ": no \"torsion_baseline\" object");
  const auto& b = doc.at("torsion_baseline");
  try {
    const int version = b.at("version").get<int>();
    if (version != kBaselineVersion)
      throw BaselineError(path + ": baseline version " + std::to_string(version) + ", this torsion-analyze reads " +
                          std::to_string(kBaselineVersion));
    const nlohmann::json m_now = nlohmann::json::parse(machine.dump());
    const nlohmann::json c_now = nlohmann::json::parse(chain.dump());
    if (const std::string d = first_difference(b.at("machine"), m_now, "/machine"); !d.empty())
      throw BaselineError(path + ": taught on another machine: " + d);
    if (const std::string d = first_difference(b.at("chain"), c_now, "/chain"); !d.empty())
      throw BaselineError(path + ": taught under another chain config: " + d);
    Baseline out;
    out.source = path;
    out.samples = b.at("samples").get<std::size_t>();
    for (std::size_t i = 0; i < diag::kFaultKinds; ++i) out.scores_db[i] = b.at("scores_db").at(kKinds[i]).get<double>();
    return out;
  } catch (const nlohmann::json::exception& e) {
    throw BaselineError(path + ": malformed baseline (" + e.what() + ")");
  }
}

void save_baseline(const std::string& path, const Baseline& b, const nlohmann::ordered_json& machine,
                   const nlohmann::ordered_json& chain) {
  nlohmann::ordered_json scores;
  for (std::size_t i = 0; i < diag::kFaultKinds; ++i) scores[kKinds[i]] = b.scores_db[i];
  nlohmann::ordered_json doc;
  doc["torsion_baseline"] = {{"version", kBaselineVersion}, {"signal", b.source}, {"samples", b.samples},
                             {"scores_db", scores}, {"machine", machine}, {"chain", chain}};
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) throw BaselineError(path + ": cannot write the baseline (" + tmp + " cannot be created)");
    out << doc.dump(1) << '\n';
    if (!out.flush()) throw BaselineError(path + ": cannot write the baseline");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw BaselineError(path + ": cannot write the baseline (rename failed)");
  }
}

std::array<double, diag::kFaultKinds> baseline_offsets(const Baseline& b, double detect_db, double margin_db) {
  std::array<double, diag::kFaultKinds> off{};
  for (std::size_t i = 0; i < diag::kFaultKinds; ++i) off[i] = b.scores_db[i] + std::max(0.0, margin_db - detect_db);
  return off;
}

}  // namespace torsion::analyze
