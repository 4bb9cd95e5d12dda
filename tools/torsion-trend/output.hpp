// SPDX-License-Identifier: Apache-2.0
#pragma once
// torsion-trend's row and event formats (docs/history.md): NDJSON, one object per row with the
// trend fields that are not NULL plus "time" (ISO-8601 UTC) after "t_ns"; or CSV with a header
// and an empty cell for NULL.

#include <cstdio>
#include <span>
#include <string>
#include <vector>

#include "daemon/history/history_reader.hpp"

namespace torsion::tools::trend {

enum class Format { json, csv };

class RowWriter {
 public:
  RowWriter(std::FILE* out, Format format, const std::vector<std::string>& fields);
  void header();  // CSV only
  void row(std::span<const daemon::history::FieldValue> values);

 private:
  std::FILE* out_;
  Format format_;
  const std::vector<std::string>& fields_;
  std::string line_;
};

void write_events(std::FILE* out, Format format, const std::vector<daemon::history::TrendEvent>& events);

}  // namespace torsion::tools::trend
