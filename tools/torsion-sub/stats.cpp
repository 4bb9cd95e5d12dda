// SPDX-License-Identifier: Apache-2.0
#include "stats.hpp"

#include <algorithm>

namespace torsion::tools::sub {
namespace {

nlohmann::json percentiles(std::vector<double> v) {
  if (v.empty()) return nullptr;
  std::sort(v.begin(), v.end());
  auto at = [&](double p) { return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5)]; };
  double sum = 0.0;
  for (double x : v) sum += x;
  return {{"n", v.size()}, {"min", v.front()}, {"p50", at(0.5)}, {"p90", at(0.9)},
          {"p99", at(0.99)}, {"max", v.back()}, {"mean", sum / static_cast<double>(v.size())}};
}

}  // namespace

void Stats::add(const nlohmann::json& s) {
  ++samples_;
  const std::int64_t received = s.value("received_ns", std::int64_t{0});
  if (s.contains("window_end_ns") && s["window_end_ns"].get<std::int64_t>() > 0) {
    from_window_end_ms_.push_back(static_cast<double>(received - s["window_end_ns"].get<std::int64_t>()) * 1e-6);
  }
  if (s.contains("analyzed_ns") && s["analyzed_ns"].get<std::int64_t>() > 0) {
    from_analyzed_ms_.push_back(static_cast<double>(received - s["analyzed_ns"].get<std::int64_t>()) * 1e-6);
  }
  std::string key = s.value("channel", s.value("node", std::string()));
  if (s.contains("kind")) key += "/" + s["kind"].get<std::string>();
  PerKey& k = keys_[key];
  if (k.samples == 0) k.first_received_ns = received;
  k.last_received_ns = received;
  ++k.samples;
}

nlohmann::json Stats::summary() const {
  nlohmann::json rates = nlohmann::json::object();
  for (const auto& [key, k] : keys_) {
    const double span_s = static_cast<double>(k.last_received_ns - k.first_received_ns) * 1e-9;
    rates[key] = {{"samples", k.samples},
                  {"rate_hz", k.samples > 1 && span_s > 0 ? static_cast<double>(k.samples - 1) / span_s : 0.0}};
  }
  return {{"samples", samples_},
          {"latency_ms", {{"from_window_end", percentiles(from_window_end_ms_)},
                          {"from_analyzed", percentiles(from_analyzed_ms_)}}},
          {"per_instance", rates}};
}

}  // namespace torsion::tools::sub
