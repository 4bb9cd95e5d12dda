// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: any bytes as a signal sidecar (signal/signal_meta.hpp). Parsing never throws,
// every problem's pointer leads into the document, and a sidecar that parses cleanly survives
// to_json_text() and parses cleanly again.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "config/json_reader.hpp"
#include "fuzz_support.hpp"
#include "signal/signal_meta.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace torsion;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  config::Problems problems;
  const nlohmann::json doc = config::parse_document(text, problems);
  if (!problems.empty()) return 0;
  signal::SignalMeta meta;
  {
    config::ObjectReader r(doc, "", problems);
    signal::parse_signal_meta(r, meta);
  }
  const std::string why = fuzz::check_problems(doc, problems.list());
  if (!why.empty()) {
    std::fprintf(stderr, "problem pointer property violated: %s\n", why.c_str());
    std::abort();
  }
  if (!problems.empty()) return 0;
  const std::string again_text = signal::to_json_text(meta);
  config::Problems again;
  const nlohmann::json again_doc = config::parse_document(again_text, again);
  signal::SignalMeta meta2;
  if (again.empty()) {
    config::ObjectReader r(again_doc, "", again);
    signal::parse_signal_meta(r, meta2);
  }
  if (!again.empty()) {
    std::fprintf(stderr, "a clean sidecar does not survive to_json_text:\n%s\n%s", again_text.c_str(),
                 again.format("round trip").c_str());
    std::abort();
  }
  return 0;
}
