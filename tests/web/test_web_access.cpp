// SPDX-License-Identifier: Apache-2.0
// torsion-web's command line, token and origin checks, and the static file mapping.
#include <sstream>
#include <vector>

#include <gtest/gtest.h>

#include "access.hpp"
#include "options.hpp"
#include "static_files.hpp"

namespace web = torsion::tools::web;

namespace {

struct Parsed {
  int rc;
  std::string err;
  web::Options options;
};

Parsed parse(std::vector<const char*> args) {
  args.insert(args.begin(), "torsion-web");
  Parsed p{0, {}, {}};
  std::ostringstream err;
  p.rc = web::parse_options(static_cast<int>(args.size()), args.data(), p.options, err);
  p.err = err.str();
  return p;
}

constexpr const char* kToken = "0123456789abcdef-XYZ";

}  // namespace

TEST(WebOptions, DefaultsAreLoopbackPort8765WithoutToken) {
  const auto p = parse({});
  EXPECT_EQ(p.rc, -1) << p.err;
  EXPECT_EQ(p.options.bind, "127.0.0.1");
  EXPECT_EQ(p.options.port, 8765);
  EXPECT_TRUE(p.options.token.empty());
  EXPECT_EQ(p.options.dds.network, "loopback");
}

TEST(WebOptions, AnyOtherAddressRequiresAToken) {
  for (const char* address : {"0.0.0.0", "192.168.1.20", "::"}) {
    const auto p = parse({"--bind", address});
    EXPECT_EQ(p.rc, 2) << address;
    EXPECT_NE(p.err.find("--token is required"), std::string::npos) << p.err;
  }
  EXPECT_EQ(parse({"--bind", "0.0.0.0", "--token", kToken}).rc, -1);
  EXPECT_EQ(parse({"--bind", "127.0.0.2"}).rc, -1);  // all of 127/8 is loopback
  EXPECT_EQ(parse({"--bind", "::1"}).rc, -1);
}

TEST(WebOptions, EveryBadArgumentIsNamed) {
  const std::vector<std::pair<std::vector<const char*>, const char*>> cases = {
      {{"--bind", "localhost"}, "--bind"},
      {{"--token", "short"}, "--token"},
      {{"--token", "0123456789abcdef/"}, "--token"},
      {{"--port", "70000"}, "--port"},
      {{"--domain", "231"}, "--domain"},
      {{"--history-hours", "0"}, "--history-hours"},
      {{"--history-hours", "nan"}, "--history-hours"},
      {{"--partition", "a*"}, "/dds/partition"},
      {{"--no-such-option"}, "--no-such-option"},
  };
  for (const auto& [args, name] : cases) {
    const auto p = parse(args);
    EXPECT_EQ(p.rc, 2) << name;
    EXPECT_NE(p.err.find(name), std::string::npos) << name << ": " << p.err;
  }
}

TEST(WebAccess, TokenFromQueryBearerOrCookie) {
  EXPECT_EQ(web::presented_token("/?a=1&token=abc&b=2", "", ""), "abc");
  EXPECT_EQ(web::presented_token("/", "Bearer  xyz ", ""), "xyz");
  EXPECT_EQ(web::presented_token("/app.js", "", "other=1; torsion_token=k1"), "k1");
  EXPECT_EQ(web::presented_token("/?mytoken=abc", "Basic abc", "xtorsion_token=1"), "");
  EXPECT_TRUE(web::token_matches(kToken, kToken));
  EXPECT_FALSE(web::token_matches(kToken, "0123456789abcdef-XYz"));
  EXPECT_FALSE(web::token_matches(kToken, "0123456789abcdef"));
  EXPECT_FALSE(web::token_matches("", ""));
}

TEST(WebAccess, BrowserOriginsMustBeOurOwnOrAllowed) {
  const std::vector<std::string> allowed{"https://app.foxglove.dev"};
  EXPECT_TRUE(web::origin_allowed("", "127.0.0.1:8765", allowed));
  EXPECT_TRUE(web::origin_allowed("http://127.0.0.1:8765", "127.0.0.1:8765", allowed));
  EXPECT_TRUE(web::origin_allowed("https://app.foxglove.dev", "127.0.0.1:8765", allowed));
  EXPECT_FALSE(web::origin_allowed("http://evil.example", "127.0.0.1:8765", allowed));
  EXPECT_FALSE(web::origin_allowed("http://127.0.0.1:9999", "127.0.0.1:8765", allowed));
}

TEST(WebStatic, ServesPlainNamesBelowTheFolderOnly) {
  EXPECT_EQ(web::resolve_static("/w", "/"), "/w/index.html");
  EXPECT_EQ(web::resolve_static("/w", "/uPlot.min.css"), "/w/uPlot.min.css");
  for (const char* bad : {"/../etc/passwd", "/a/../../x", "/.hidden", "//etc/passwd", "/a%2e", "/dir/", "x", ""})
    EXPECT_FALSE(web::resolve_static("/w", bad).has_value()) << bad;
  EXPECT_EQ(web::mime_type("/w/app.js"), "text/javascript; charset=utf-8");
  EXPECT_EQ(web::target_path("/app.js?token=1"), "/app.js");
}
