// SPDX-License-Identifier: Apache-2.0
#include "daemon/dds/dds_config.hpp"

#include <unistd.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "daemon/dds/profile_check.hpp"

namespace torsion::daemon::dds {
namespace {

// Config validation reports problems; it never throws on a path that is too long or unreadable.
bool is_regular_file_noexcept(const std::string& path) {
  std::error_code ec;
  return std::filesystem::is_regular_file(path, ec);
}
bool is_directory_noexcept(const std::string& path) {
  std::error_code ec;
  return std::filesystem::is_directory(path, ec);
}


constexpr int kMaxDomainId = 230;  // DDSI port mapping: 7400 + 250 * domain must stay < 65536

// XML text content escape; paths may contain '&' or '<'.
std::string xml_escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// Why `text` cannot go into Cyclone's XML configuration as it is, or "": Cyclone's parser drops
// control characters (a NUL even ends the whole configuration string) and trims the white space
// around an element's text, so such a path would name another file there (fuzz_dds_profile).
std::string not_carried_by_cyclone_xml(const std::string& text, bool element_text) {
  for (const char c : text)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F)
      return "contains a control character or NUL, which Cyclone DDS's XML configuration cannot carry";
  if (element_text && !text.empty() && text.back() == ' ') return "ends in a space, which Cyclone DDS would drop";
  return {};
}

std::string file_uri(const std::string& path) {
  return "file:" + std::filesystem::absolute(path).string();
}

void parse_security(torsion::config::ObjectReader& r, SecurityConfig& out) {
  r.optional("enabled", out.enabled);
  const std::array<std::pair<const char*, std::string*>, 6> files{{
      {"identity_ca", &out.identity_ca},
      {"identity_certificate", &out.identity_certificate},
      {"private_key", &out.private_key},
      {"permissions_ca", &out.permissions_ca},
      {"governance", &out.governance},
      {"permissions", &out.permissions},
  }};
  for (const auto& [key, value] : files) {
    r.optional(key, *value);
    if (!out.enabled) continue;
    if (value->empty()) {
      r.report(key, "required when security is enabled (a file path)");
    } else if (const std::string why = not_carried_by_cyclone_xml(*value, true); !why.empty()) {
      r.report(key, why);
    } else if (!is_regular_file_noexcept(*value)) {
      r.report(key, "no such file '" + *value + "'");
    }
  }
  r.optional("plugin_dir", out.plugin_dir);
  if (out.enabled && !out.plugin_dir.empty()) {
    if (const std::string why = not_carried_by_cyclone_xml(out.plugin_dir, false); !why.empty()) {
      r.report("plugin_dir", why);
    } else if (!is_directory_noexcept(out.plugin_dir)) {
      r.report("plugin_dir", "no such directory '" + out.plugin_dir + "'");
    }
  }
  r.finish();
}

// docs/topics.md: a profile that would leave Cyclone on its defaults is refused (profile_check.hpp).
void check_profile_file(torsion::config::ObjectReader& r, const std::string& path, std::uint32_t domain_id) {
  try {
    for (const auto& problem : check_profile_xml(read_profile_file(path), domain_id))
      r.report("network", "profile '" + path + "' " + problem);
  } catch (const std::runtime_error& e) {
    r.report("network", e.what());
  }
}

}  // namespace

std::string default_security_plugin_dir() { return TORSION_DDS_SECURITY_PLUGIN_DIR; }

void parse_dds_config(torsion::config::ObjectReader& r, DdsConfig& out) {
  r.optional("domain_id", out.domain_id, torsion::config::Range::closed(0, kMaxDomainId));
  r.optional("partition", out.partition);
  if (out.partition.find_first_of("*?[]") != std::string::npos) {
    r.report("partition", "must be a plain name, not a wildcard pattern");
  }
  r.optional("network", out.network);
  if (out.network.empty()) {
    r.report("network", "must be \"loopback\" or the path of a Cyclone DDS XML profile");
  } else if (out.network != "loopback" && !is_regular_file_noexcept(out.network)) {
    r.report("network", "no such profile file '" + out.network + "'");
  } else if (out.network != "loopback") {
    check_profile_file(r, out.network, out.domain_id);
  }
  r.optional("node", out.node);
  if (out.node.size() > 63) r.report("node", "longer than 63 characters");
  r.optional("publish_spectra", out.publish_spectra);
  r.optional("indicator_depth", out.indicator_depth, torsion::config::Range::closed(1, 1000));
  r.optional("alarm_depth", out.alarm_depth, torsion::config::Range::closed(1, 1000));
  auto security = r.object("security");
  parse_security(security, out.security);
  r.finish();
}

std::string loopback_profile_xml() {
  // Cyclone DDS 0.10 schema (General/Interfaces replaced NetworkInterfaceAddress in 0.9).
  return "<CycloneDDS><Domain id=\"any\">"
         "<General>"
         "<Interfaces><NetworkInterface name=\"lo\"/></Interfaces>"
         "<AllowMulticast>false</AllowMulticast>"
         "</General>"
         "<Discovery>"
         "<ParticipantIndex>auto</ParticipantIndex>"
         "<MaxAutoParticipantIndex>50</MaxAutoParticipantIndex>"
         "<Peers><Peer address=\"127.0.0.1\"/></Peers>"
         "</Discovery>"
         "</Domain></CycloneDDS>";
}

std::string interop_xml() {
  // Key hashes in every keyed sample, the SPDP/SEDP disposals at shutdown included: Fast DDS 2.9
  // identifies a disposed participant or writer only by the key hash, so without it a Fast DDS
  // reader notices that torsiond left only when the lease runs out (docs/topics.md).
  return "<CycloneDDS><Domain id=\"any\"><Internal><GenerateKeyhash>true</GenerateKeyhash></Internal>"
         "</Domain></CycloneDDS>";
}

std::string security_xml(const SecurityConfig& s) {
  if (!s.enabled) return {};
  const std::string dir = s.plugin_dir.empty() ? default_security_plugin_dir() : s.plugin_dir;
  auto library = [&](const char* name, const char* init, const char* fini) {
    return "<Library path=\"" + xml_escape(dir + "/libdds_security_" + name + ".so") +
           "\" initFunction=\"" + init + "\" finalizeFunction=\"" + fini + "\"/>";
  };
  auto file = [](const std::string& path) { return xml_escape(file_uri(path)); };
  return "<CycloneDDS><Domain id=\"any\"><Security>"
         "<Authentication>" +
         library("auth", "init_authentication", "finalize_authentication") +
         "<IdentityCertificate>" + file(s.identity_certificate) + "</IdentityCertificate>"
         "<IdentityCA>" + file(s.identity_ca) + "</IdentityCA>"
         "<PrivateKey>" + file(s.private_key) + "</PrivateKey>"
         "</Authentication>"
         "<AccessControl>" +
         library("ac", "init_access_control", "finalize_access_control") +
         "<PermissionsCA>" + file(s.permissions_ca) + "</PermissionsCA>"
         "<Governance>" + file(s.governance) + "</Governance>"
         "<Permissions>" + file(s.permissions) + "</Permissions>"
         "</AccessControl>"
         "<Cryptographic>" +
         library("crypto", "init_crypto", "finalize_crypto") +
         "</Cryptographic>"
         "</Security></Domain></CycloneDDS>";
}

std::string domain_config_string(const DdsConfig& config) {
  std::string xml;
  if (config.network == "loopback") {
    xml = loopback_profile_xml();
  } else {
    try {
      xml = read_profile_file(config.network);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(std::string("dds: ") + e.what());
    }
  }
  return xml + interop_xml() + security_xml(config.security);
}

std::string node_name(const DdsConfig& config) {
  if (!config.node.empty()) return config.node;
  std::array<char, 256> host{};
  if (gethostname(host.data(), host.size() - 1) != 0) return "torsiond";
  std::string name(host.data());
  if (name.size() > 63) name.resize(63);
  return name.empty() ? "torsiond" : name;
}

}  // namespace torsion::daemon::dds
