// SPDX-License-Identifier: Apache-2.0
#include "config/json_reader.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

using torsion::config::ObjectReader;
using torsion::config::Problems;
using torsion::config::Range;

namespace {
nlohmann::json doc(const char* text) { return nlohmann::json::parse(text); }
}  // namespace

TEST(JsonReader, ReadsTypedValuesAndKeepsDefaults) {
  const auto j = doc(R"({"rate_hz": 48000, "name": "a", "on": true})");
  Problems problems;
  ObjectReader r(j, "", problems);
  double rate = 0;
  std::string name;
  bool on = false;
  int absent = 7;
  r.required("rate_hz", rate, Range::positive());
  r.optional("name", name);
  r.optional("on", on);
  r.optional("absent", absent);
  r.finish();
  EXPECT_TRUE(problems.empty()) << problems.format("t");
  EXPECT_EQ(rate, 48000);
  EXPECT_EQ(name, "a");
  EXPECT_TRUE(on);
  EXPECT_EQ(absent, 7);
}

TEST(JsonReader, CollectsEveryProblemWithItsPointer) {
  const auto j = doc(R"({"sources": [{"sample_rate_hz": -1, "bogus": 1, "name": 3}], "n": 1.5})");
  Problems problems;
  ObjectReader root(j, "", problems);
  const auto* sources = root.array("sources", true);
  ASSERT_NE(sources, nullptr);
  ObjectReader s((*sources)[0], "/sources/0", problems);
  double rate = 1;
  std::string name;
  s.required("sample_rate_hz", rate, Range::positive());
  s.optional("name", name);
  s.finish();
  int n = 0;
  root.optional("n", n);
  double missing = 0;
  root.required("missing", missing);
  root.finish();
  ASSERT_EQ(problems.size(), 5u) << problems.format("t");
  const auto& l = problems.list();
  EXPECT_EQ(l[0].pointer, "/sources/0/sample_rate_hz");
  EXPECT_NE(l[0].message.find("> 0"), std::string::npos);
  EXPECT_EQ(l[1].pointer, "/sources/0/name");
  EXPECT_EQ(l[2].pointer, "/sources/0/bogus");
  EXPECT_EQ(l[2].message, "unknown key");
  EXPECT_EQ(l[3].pointer, "/n");
  EXPECT_EQ(l[4].pointer, "/missing");
  EXPECT_EQ(rate, 1) << "a rejected value leaves the default";
}

TEST(JsonReader, EnumsCommentsAndEscapedPointers) {
  enum class Race { inner, outer };
  const auto j = doc(R"({"race": "cage", "a/b": 1, "k_comment": "source: Harris 2006", "comment": ["x"]})");
  Problems problems;
  ObjectReader r(j, "", problems);
  Race race = Race::inner;
  r.optional_enum("race", race, {{"inner", Race::inner}, {"outer", Race::outer}});
  r.finish();
  ASSERT_EQ(problems.size(), 2u) << problems.format("t");
  EXPECT_EQ(problems.list()[0].pointer, "/race");
  EXPECT_NE(problems.list()[0].message.find("\"inner\", \"outer\""), std::string::npos);
  EXPECT_EQ(problems.list()[1].pointer, "/a~1b");
  EXPECT_THROW(problems.throw_if_any("cfg.json"), torsion::config::ConfigError);
}

TEST(JsonReader, SyntaxErrorsAreProblemsNotExceptions) {
  Problems problems;
  const auto j = torsion::config::parse_document("{\"a\": ", problems);
  EXPECT_TRUE(j.is_null());
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems.list()[0].message.find("not valid JSON"), std::string::npos);
}

// Found by tests/fuzz: a number no double can hold made nlohmann throw out_of_range, which
// escaped parse_document and ended the process.
TEST(JsonReader, NumberOverflowIsAProblemNotACrash) {
  Problems problems;
  const auto j = torsion::config::parse_document(R"({"sample_rate_hz": 1e400})", problems);
  EXPECT_TRUE(j.is_null());
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems.list()[0].message.find("not valid JSON"), std::string::npos);
}

// A document nested 60,000 levels deep overflowed the stack in describe_value's dump (every
// config, sidecar and reload): it is refused while parsing. Configs nest 6 levels; 128 pass.
TEST(JsonReader, DeeplyNestedDocumentIsAProblemNotACrash) {
  for (const char* open : {"[", "{\"a\":"}) {
    std::string text;
    const std::string o = open, c = o == "[" ? "]" : "}";
    for (int i = 0; i < 60000; ++i) text += o;
    text += "1";
    for (int i = 0; i < 60000; ++i) text += c;
    Problems problems;
    const auto j = torsion::config::parse_document("{\"window\": " + text + "}", problems);
    EXPECT_TRUE(j.is_null());
    ASSERT_EQ(problems.size(), 1u);
    EXPECT_NE(problems.list()[0].message.find("nested more than 128 levels"), std::string::npos)
        << problems.list()[0].message;
  }
  std::string ok = "1";
  for (int i = 0; i < 120; ++i) ok = "[" + ok + "]";
  Problems problems;
  EXPECT_FALSE(torsion::config::parse_document(ok, problems).is_null());
  EXPECT_TRUE(problems.empty());
}

TEST(JsonReader, LongValuesAreCutOnACharacterBoundary) {
  // 36 ASCII bytes then a 2-byte character straddling the cut at byte 37 of the dump.
  const auto j = nlohmann::json(std::string(35, 'a') + "\xc3\xa9" + std::string(10, 'b'));
  const std::string d = torsion::config::describe_value(j);
  EXPECT_NO_THROW(static_cast<void>(nlohmann::json(d).dump()));
  EXPECT_NE(d.find("..."), std::string::npos);
}

// Issue 13: load_document read a file of any size (and /dev/zero for ever).
TEST(JsonReader, Issue13OversizedDocumentIsRefusedWithItsSize) {
  const std::filesystem::path p =
      std::filesystem::temp_directory_path() / ("torsion-json-big-" + std::to_string(::getpid()) + ".json");
  { std::ofstream(p) << "{}"; }
  std::filesystem::resize_file(p, (std::uintmax_t{64} << 20) + 1);  // sparse: no disk used
  for (const std::string& path : {p.string(), std::string("/dev/zero")}) {
    Problems problems;
    const auto doc = torsion::config::load_document(path, problems);
    EXPECT_TRUE(doc.is_null()) << path;
    ASSERT_EQ(problems.size(), 1u) << path;
    EXPECT_NE(problems.list()[0].message.find("larger than 64 MiB"), std::string::npos) << problems.list()[0].message;
    EXPECT_NE(problems.list()[0].message.find(path), std::string::npos) << problems.list()[0].message;
  }
  std::filesystem::remove(p);
}
