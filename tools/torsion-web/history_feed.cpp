// SPDX-License-Identifier: Apache-2.0
#include "history_feed.hpp"

#include <ctime>
#include <deque>
#include <span>

#include <nlohmann/json.hpp>

#include "daemon/history/history_reader.hpp"

namespace torsion::tools::web {
namespace {

using daemon::history::FieldValue;

std::int64_t realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

// torsion-trend's rule: a NULL field is left out.
nlohmann::json row_json(std::span<const FieldValue> values, const std::vector<std::string>& fields) {
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t i = 0; i < values.size() && i < fields.size(); ++i) {
    const auto& v = values[i];
    switch (v.kind) {
      case FieldValue::Kind::null: break;
      case FieldValue::Kind::integer: j[fields[i]] = v.integer; break;
      case FieldValue::Kind::real: j[fields[i]] = v.real; break;
      case FieldValue::Kind::text: j[fields[i]] = std::string(v.text); break;
    }
  }
  j["topic"] = kHistoryTopic;
  return j;
}

}  // namespace

std::vector<HistoryMessage> read_history(const std::string& path, double hours, std::size_t max_rows) {
  daemon::history::HistoryReader reader(path);
  daemon::history::TrendQuery q;
  const std::int64_t now = realtime_ns();
  q.since_ns = now - static_cast<std::int64_t>(hours * 3600e9);
  const auto& fields = daemon::history::trend_fields();
  std::deque<HistoryMessage> kept;  // the newest max_rows, read oldest first
  reader.rows(q, [&](std::span<const FieldValue> values) {
    nlohmann::json j = row_json(values, fields);
    const std::int64_t t = j.value("t_ns", std::int64_t{0});
    kept.push_back({t, j.dump()});
    if (kept.size() > max_rows) kept.pop_front();
  });
  return {std::make_move_iterator(kept.begin()), std::make_move_iterator(kept.end())};
}

}  // namespace torsion::tools::web
