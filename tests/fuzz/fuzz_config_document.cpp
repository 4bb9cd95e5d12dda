// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: any bytes as the daemon's config document. parse_document and
// parse_daemon_config never throw (an escaping exception aborts the run) and every problem they
// report has a JSON pointer that leads into the document (fuzz_support.hpp).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "config/json_reader.hpp"
#include "daemon/app/daemon_config.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace torsion;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  config::Problems problems;
  const nlohmann::json doc = config::parse_document(text, problems);
  if (!problems.empty()) {
    if (!doc.is_null() || problems.size() != 1 || !problems.list()[0].pointer.empty()) std::abort();
    return 0;
  }
  (void)daemon::app::parse_daemon_config(doc, problems);
  const std::string why = fuzz::check_problems(doc, problems.list());
  if (!why.empty()) {
    std::fprintf(stderr, "problem pointer property violated: %s\n", why.c_str());
    std::abort();
  }
  return 0;
}
