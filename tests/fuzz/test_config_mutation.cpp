// SPDX-License-Identifier: Apache-2.0
// Mutation fuzzing of the daemon config (the gcc build's counterpart of fuzz_config_document):
// tens of thousands of structured and byte-level mutations of configs/torsiond.json never crash,
// never throw anything but config::ConfigError, and every problem's JSON pointer leads into the
// document (fuzz_support.hpp says exactly what "leads into" means).
#include <cstdint>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "config/json_reader.hpp"
#include "daemon/app/daemon_config.hpp"
#include "fuzz_support.hpp"
#include "mutate_json.hpp"

namespace {

using namespace torsion;
using nlohmann::json;

// Mutated strings may hold invalid UTF-8: the text then carries U+FFFD (parse_document would
// refuse the raw bytes anyway; mutate_bytes covers that).
std::string safe_dump(const json& doc, int indent = -1) {
  return doc.dump(indent, ' ', false, json::error_handler_t::replace);
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

const std::string& default_text() {
  static const std::string text = read_text(std::string(TORSION_SOURCE_DIR) + "/configs/torsiond.json");
  return text;
}

// Parses `text` as the whole daemon config; returns "" or why the run is wrong.
std::string run_text(const std::string& text, std::size_t& problem_count) {
  config::Problems problems;
  json doc;
  try {
    doc = config::parse_document(text, problems);
    if (problems.empty()) (void)daemon::app::parse_daemon_config(doc, problems);
  } catch (const std::exception& e) {
    return std::string("parse threw ") + typeid(e).name() + ": " + e.what();
  } catch (...) {
    return "parse threw a non-std exception";
  }
  problem_count = problems.size();
  if (doc.is_null()) return problems.size() == 1 && problems.list()[0].pointer.empty() ? "" : "bad syntax report";
  return fuzz::check_problems(doc, problems.list());
}

}  // namespace

TEST(ConfigFuzz, TheShippedConfigIsClean) {
  ASSERT_FALSE(default_text().empty()) << "configs/torsiond.json not found";
  std::size_t n = 99;
  EXPECT_EQ(run_text(default_text(), n), "");
  EXPECT_EQ(n, 0u);
}

// The oracle itself must be able to say no.
TEST(ConfigFuzz, PointerCheckRefusesPointersIntoNowhere) {
  const json doc = json::parse(R"({"a": {"b": [1, {"c": 2}]}, "x~/y": 1})");
  using config::Problem;
  EXPECT_EQ(fuzz::check_problem(doc, Problem{"/a/b/1/c", "expected a string, got number 2"}), "");
  EXPECT_EQ(fuzz::check_problem(doc, Problem{"/x~0~1y", "unknown key"}), "");
  EXPECT_EQ(fuzz::check_problem(doc, Problem{"/a/d", "missing required key (expected a number)"}), "");
  EXPECT_EQ(fuzz::check_problem(doc, Problem{"/a/e/f", "missing required key (expected a number)"}), "");
  EXPECT_EQ(fuzz::check_problem(doc, Problem{"/a/d", "must not exceed length"}), "");
  EXPECT_NE(fuzz::check_problem(doc, Problem{"/a/e/f", "must be odd"}), "");
  EXPECT_NE(fuzz::check_problem(doc, Problem{"/a/b", "missing required key (expected an array)"}), "");
  EXPECT_NE(fuzz::check_problem(doc, Problem{"/a/q", "unknown key"}), "");
  EXPECT_NE(fuzz::check_problem(doc, Problem{"/a/q", "expected a number, got string \"1\""}), "");
  EXPECT_NE(fuzz::check_problem(doc, Problem{"/a/b/01/c", "must be odd"}), "");  // no leading zeros
  EXPECT_NE(fuzz::check_problem(doc, Problem{"/a/b/01/c/d", "missing required key"}), "");
  EXPECT_NE(fuzz::check_problem(doc, Problem{"a", "x"}), "");
  EXPECT_NE(fuzz::check_problem(doc, Problem{"/x~2", "x"}), "");
}

TEST(ConfigFuzz, StructuredMutationsOnlyEverReportProblemsWithPointersIntoTheDocument) {
  const json base = json::parse(default_text());
  std::mt19937_64 rng(20191106);
  constexpr int kRuns = 20000;
  int with_problems = 0;
  for (int i = 0; i < kRuns; ++i) {
    json doc = base;
    const int mutations = 1 + static_cast<int>(rng() % 3);
    for (int m = 0; m < mutations; ++m) fuzz::mutate_once(doc, rng);
    const std::string text = safe_dump(doc);
    std::size_t n = 0;
    const std::string why = run_text(text, n);
    ASSERT_EQ(why, "") << "run " << i << ", document:\n" << text.substr(0, 4000);
    if (n > 0) ++with_problems;
  }
  // Most mutations break something, some are harmless (a deleted optional key).
  EXPECT_GT(with_problems, kRuns / 2);
  EXPECT_LT(with_problems, kRuns);
}

TEST(ConfigFuzz, ByteMutationsOfTheTextNeverThrow) {
  std::mt19937_64 rng(1492);
  for (int i = 0; i < 20000; ++i) {
    const std::string text = fuzz::mutate_bytes(default_text(), rng);
    std::size_t n = 0;
    const std::string why = run_text(text, n);
    ASSERT_EQ(why, "") << "run " << i << ", document:\n" << text;
  }
}

// Through the file loader: only ConfigError, naming the file, with the same problems as the
// in-memory parse.
TEST(ConfigFuzz, LoadDaemonConfigThrowsOnlyConfigError) {
  const fuzz::ScratchDir dir;
  const json base = json::parse(default_text());
  std::mt19937_64 rng(77);
  int thrown = 0;
  for (int i = 0; i < 1500; ++i) {
    json doc = base;
    for (int m = 0; m < 2; ++m) fuzz::mutate_once(doc, rng);
    const std::string text = i % 3 == 0 ? fuzz::mutate_bytes(safe_dump(doc, 1), rng) : safe_dump(doc, 1);
    const std::string path = dir.write("torsiond.json", text.data(), text.size());
    config::Problems expected;
    try {
      const json parsed = config::parse_document(text, expected);
      if (expected.empty()) (void)daemon::app::parse_daemon_config(parsed, expected);
    } catch (const std::exception& e) {
      FAIL() << "parsing threw " << typeid(e).name() << ": " << e.what() << "\n" << text.substr(0, 4000);
    }
    try {
      const daemon::app::DaemonConfig cfg = daemon::app::load_daemon_config(path);
      EXPECT_TRUE(expected.empty()) << text;
      EXPECT_EQ(cfg.path, path);
    } catch (const config::ConfigError& e) {
      ++thrown;
      EXPECT_EQ(e.source(), path);
      ASSERT_EQ(e.problems().size(), expected.size()) << text;
      for (std::size_t k = 0; k < expected.size(); ++k) {
        EXPECT_EQ(e.problems()[k].pointer, expected.list()[k].pointer);
        EXPECT_EQ(e.problems()[k].message, expected.list()[k].message);
      }
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
    } catch (const std::exception& e) {
      FAIL() << "load_daemon_config threw " << typeid(e).name() << ": " << e.what() << "\n" << text.substr(0, 4000);
    }
  }
  EXPECT_GT(thrown, 500);
}
