// SPDX-License-Identifier: Apache-2.0
#pragma once
// Checks of a Cyclone DDS XML profile (the "dds.network" file), so that a bad one is refused
// instead of Cyclone falling back to its defaults (every interface, multicast discovery), which
// docs/topics.md promises never happens.
//
// check_profile_xml: what can be seen without DDS, run wherever the config is parsed: the file is
// not empty, is well-formed XML under <CycloneDDS>, has a <Domain> for the configured domain id
// (id "any", no id, or that number), which names its network interfaces explicitly, and every
// interface named or addressed exists on this host.
// probe_domain_config: Cyclone's own verdict (unknown elements, bad values): creates a domain with
// the configuration, capturing Cyclone's warnings and errors, and deletes it again. It opens
// sockets on the profile's interfaces for a moment; torsiond --check-config runs it.

#include <cstdint>
#include <string>
#include <vector>

namespace torsion::daemon::dds {

// The profile file's text, without a leading XML declaration (Cyclone's configuration-string
// parser rejects one). Throws std::runtime_error naming the file when it cannot be read or is
// larger than 1 MiB.
[[nodiscard]] std::string read_profile_file(const std::string& path);

// Problems of the profile, each a sentence; empty when it passes.
[[nodiscard]] std::vector<std::string> check_profile_xml(const std::string& xml, std::uint32_t domain_id);

// Problems Cyclone reports creating domain `domain_id` from `config_string`; empty when it
// created the domain without a warning. Must not run while this process has that domain.
[[nodiscard]] std::vector<std::string> probe_domain_config(std::uint32_t domain_id, const std::string& config_string);

}  // namespace torsion::daemon::dds
