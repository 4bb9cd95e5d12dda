// SPDX-License-Identifier: Apache-2.0
#pragma once
// The "dds" section of the daemon config, and the Cyclone DDS domain configuration built from it.
//
// Cyclone's built-in default picks the external interface and multicasts discovery, which is not
// acceptable on shared machines. So the domain is always created with an explicit configuration
// passed to dds_create_domain(): the embedded loopback profile unless "network" names a Cyclone XML
// profile file (a rig). Environment variables such as CYCLONEDDS_URI are never consulted.

#include <cstdint>
#include <string>

#include "config/json_reader.hpp"

namespace torsion::daemon::dds {

// DDS Security (OMG DDS-Security 1.1 builtin plugins). Paths are PEM files or S/MIME signed XML
// documents as produced by scripts/make-test-ca. Off by default.
struct SecurityConfig {
  bool enabled = false;
  std::string identity_ca;           // PEM, CA that signed every participant's identity
  std::string identity_certificate;  // PEM, this participant's certificate
  std::string private_key;           // PEM, this participant's private key
  std::string permissions_ca;        // PEM, CA that signed governance and permissions
  std::string governance;            // S/MIME signed governance document (.p7s)
  std::string permissions;           // S/MIME signed permissions document (.p7s)
  // Folder holding libdds_security_{auth,ac,crypto}.so; "" = default_security_plugin_dir().
  std::string plugin_dir;
};

struct DdsConfig {
  std::uint32_t domain_id = 0;       // DDS domain, 0..230
  std::string partition = "torsion"; // publisher/subscriber partition ("" = default partition)
  std::string network = "loopback"; // "loopback" or a path to a Cyclone DDS XML profile
  std::string node;                  // Status key; "" = the host name
  bool publish_spectra = true;       // write OrderSpectrum samples (the largest topic)
  int indicator_depth = 8;           // keep-last depth per channel of torsion/indicators
  int alarm_depth = 16;              // keep-last depth per channel of torsion/alarms
  SecurityConfig security;
};

// Where Debian's libddsc0debian keeps the security plugins on this build's architecture: beside
// libddsc, in its multiarch folder (found by CMake; TORSION_DDS_SECURITY_PLUGIN_DIR overrides).
[[nodiscard]] std::string default_security_plugin_dir();

// Reads the section (every key optional), reports problems through the reader, calls r.finish().
void parse_dds_config(torsion::config::ObjectReader& r, DdsConfig& out);

// The embedded loopback profile: interface lo, no multicast, unicast discovery to 127.0.0.1,
// automatic participant index up to 50 participants per host.
[[nodiscard]] std::string loopback_profile_xml();

// The fragment every domain gets, whatever its profile: key hashes in outgoing data, so that
// other vendors' readers see torsiond's participant and writers leave at shutdown.
[[nodiscard]] std::string interop_xml();

// The security fragment (<Security>...</Security>) for the config, or "" when disabled.
[[nodiscard]] std::string security_xml(const SecurityConfig& security);

// The complete configuration string for dds_create_domain(): the loopback profile or the named
// profile file, plus the interop fragment and the security fragment. Throws std::runtime_error when a profile is unreadable.
[[nodiscard]] std::string domain_config_string(const DdsConfig& config);

// The Status key: config.node, or the host name when empty.
[[nodiscard]] std::string node_name(const DdsConfig& config);

}  // namespace torsion::daemon::dds
