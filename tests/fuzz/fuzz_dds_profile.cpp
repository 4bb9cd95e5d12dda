// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: the DDS profile loader, the pure part only. It never creates a Cyclone
// domain (probe_domain_config is not called), so it opens no DDS sockets; check_profile_xml asks
// the kernel only whether a named interface exists (if_nametoindex, getifaddrs). scripts/fuzz
// still runs it inside a private network namespace where unshare is permitted.
//
// The first byte picks the mode, the rest is the text:
//   bit 7 clear: a profile. Bits 0..5 are the domain id, bit 6 sends the text through
//     read_profile_file (a scratch file; it strips the XML declaration) as parse_dds_config does.
//     check_profile_xml never throws, reports each problem as a sentence, and an empty text is
//     exactly one "is empty" problem.
//   bit 7 set: the security fragment. The text, split at '\n', gives the six file paths and the
//     plugin folder of an enabled SecurityConfig. security_xml must come out well-formed for
//     Cyclone's own XML parser, and every path must read back from it exactly as given (xml_escape
//     is what stands between a path with '&', '<' or '"' and a broken or different configuration).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <dds/ddsrt/xmlparser.h>

#include "daemon/dds/dds_config.hpp"
#include "daemon/dds/profile_check.hpp"
#include "fuzz_support.hpp"

namespace {

using namespace torsion::daemon::dds;

const torsion::fuzz::ScratchDir& scratch() {
  static const torsion::fuzz::ScratchDir dir;
  return dir;
}

[[noreturn]] void fail(const std::string& why, const std::string& text) {
  std::fprintf(stderr, "%s\n--- text ---\n%s\n", why.c_str(), text.c_str());
  std::abort();
}

void check_profile(std::uint8_t sel, const std::string& text) {
  const std::uint32_t domain_id = sel & 0x3F;
  std::string xml = text;
  if ((sel & 0x40) != 0) xml = read_profile_file(scratch().write("profile.xml", text.data(), text.size()));
  const std::vector<std::string> problems = check_profile_xml(xml, domain_id);
  for (const auto& p : problems)
    if (p.empty()) fail("check_profile_xml reported an empty problem", xml);
  if (xml.find_first_not_of(" \t\n\v\f\r") == std::string::npos &&
      (problems.size() != 1 || problems[0].rfind("is empty", 0) != 0))
    fail("an empty profile is not reported as exactly one 'is empty' problem", xml);
}

// What Cyclone's parser hands back of the fragment: the attributes and text of every element.
struct Parsed {
  std::vector<std::string> values;
  std::string error;
};
int on_open(void* p, uintptr_t, uintptr_t* self, const char*, int) {
  *self = static_cast<Parsed*>(p)->values.size();
  return 0;
}
int on_attr(void* p, uintptr_t, const char*, const char* value, int) {
  static_cast<Parsed*>(p)->values.emplace_back(value);
  return 0;
}
int on_data(void* p, uintptr_t, const char* data, int) {
  static_cast<Parsed*>(p)->values.emplace_back(data);
  return 0;
}
int on_close(void*, uintptr_t, int) { return 0; }
void on_error(void* p, const char* msg, int line) {
  static_cast<Parsed*>(p)->error = std::string(msg) + " (line " + std::to_string(line) + ")";
}

void check_security(const std::string& text) {
  std::vector<std::string> fields(1);
  for (char c : text) {
    if (c == '\n' && fields.size() < 7) fields.emplace_back();
    else fields.back() += c;
  }
  fields.resize(7);
  // What parse_security guarantees of an enabled config before security_xml is ever called:
  // every file path is given, no string holds a control character or NUL, and no file path ends
  // in a space (Cyclone's parser would drop those; this target found that, see docs/fuzzing.md).
  for (std::size_t i = 0; i < 6; ++i)
    if (fields[i].empty() || fields[i].back() == ' ') return;
  for (const auto& f : fields)
    for (const char c : f)
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F) return;
  SecurityConfig s;
  s.enabled = true;
  s.identity_ca = fields[0];
  s.identity_certificate = fields[1];
  s.private_key = fields[2];
  s.permissions_ca = fields[3];
  s.governance = fields[4];
  s.permissions = fields[5];
  s.plugin_dir = fields[6];
  const std::string xml = security_xml(s);

  Parsed parsed;
  const ddsrt_xmlp_callbacks cb{on_open, on_attr, on_data, on_close, on_error};
  ddsrt_xmlp_state* st = ddsrt_xmlp_new_string(xml.c_str(), &parsed, &cb);
  const int rc = ddsrt_xmlp_parse(st);
  ddsrt_xmlp_free(st);
  if (rc != 0) fail("security_xml is not well-formed for Cyclone: " + parsed.error, xml);

  const std::string dir = s.plugin_dir.empty() ? default_security_plugin_dir() : s.plugin_dir;
  std::vector<std::string> expected;
  for (const char* lib : {"auth", "ac", "crypto"}) expected.push_back(dir + "/libdds_security_" + lib + ".so");
  for (const auto& path : {s.identity_certificate, s.identity_ca, s.private_key, s.permissions_ca, s.governance,
                           s.permissions})
    expected.push_back("file:" + std::filesystem::absolute(path).string());
  for (const auto& want : expected) {
    bool found = false;
    for (const auto& got : parsed.values) found = found || got == want;
    if (!found) fail("security_xml: '" + want + "' does not read back from the fragment", xml);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  if ((data[0] & 0x80) != 0) check_security(text);
  else check_profile(data[0], text);
  return 0;
}
