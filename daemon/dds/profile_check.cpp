// SPDX-License-Identifier: Apache-2.0
#include "daemon/dds/profile_check.hpp"

#include <ifaddrs.h>
#include <net/if.h>
#include <netdb.h>
#include <sys/socket.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <fstream>
#include <map>
#include <mutex>
#include <stdexcept>

#include <dds/dds.h>
#include <dds/ddsrt/log.h>
#include <dds/ddsrt/xmlparser.h>

namespace torsion::daemon::dds {
namespace {

constexpr std::size_t kMaxProfileBytes = std::size_t{1} << 20;

// The document as a flat tree: node i's parent is nodes[i].parent - 1 (0: the root's parent).
struct Node {
  std::string name;
  std::size_t parent = 0;
  std::map<std::string, std::string> attrs;
  std::string data;
};
struct Tree {
  std::vector<Node> nodes;
  std::string error;  // the parser's message, when not well-formed
};

int on_open(void* t, uintptr_t parent, uintptr_t* self, const char* name, int /*line*/) {
  auto& tree = *static_cast<Tree*>(t);
  tree.nodes.push_back({name, static_cast<std::size_t>(parent), {}, {}});
  *self = tree.nodes.size();
  return 0;
}
int on_attr(void* t, uintptr_t self, const char* name, const char* value, int /*line*/) {
  static_cast<Tree*>(t)->nodes[self - 1].attrs[name] = value;
  return 0;
}
int on_data(void* t, uintptr_t self, const char* data, int /*line*/) {
  static_cast<Tree*>(t)->nodes[self - 1].data += data;
  return 0;
}
int on_close(void* /*t*/, uintptr_t /*self*/, int /*line*/) { return 0; }
void on_error(void* t, const char* msg, int line) {
  static_cast<Tree*>(t)->error = std::string(msg) + " (line " + std::to_string(line) + ")";
}

Tree parse(const std::string& xml) {
  Tree tree;
  const ddsrt_xmlp_callbacks cb{on_open, on_attr, on_data, on_close, on_error};
  ddsrt_xmlp_state* st = ddsrt_xmlp_new_string(xml.c_str(), &tree, &cb);
  if (ddsrt_xmlp_parse(st) != 0 && tree.error.empty()) tree.error = "not well-formed XML";
  ddsrt_xmlp_free(st);
  return tree;
}

std::string trimmed(std::string s) {
  const auto space = [](unsigned char c) { return std::isspace(c) != 0; };
  s.erase(s.begin(), std::find_if_not(s.begin(), s.end(), space));
  s.erase(std::find_if_not(s.rbegin(), s.rend(), space).base(), s.end());
  return s;
}

bool iequals(const std::string& a, const char* b) {
  const std::string bb(b);
  return a.size() == bb.size() &&
         std::equal(a.begin(), a.end(), bb.begin(), [](char x, char y) { return std::tolower(x) == std::tolower(y); });
}

// Children of node index+1 named `name` (Cyclone's element names are case-insensitive).
std::vector<std::size_t> children(const Tree& t, std::size_t parent, const char* name) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < t.nodes.size(); ++i)
    if (t.nodes[i].parent == parent && iequals(t.nodes[i].name, name)) out.push_back(i + 1);
  return out;
}

bool domain_applies(const Node& d, std::uint32_t domain_id) {
  const auto it = d.attrs.find("id");
  if (it == d.attrs.end() || iequals(trimmed(it->second), "any")) return true;
  return trimmed(it->second) == std::to_string(domain_id);
}

// Whether this host has an interface of that name, or with that numeric address.
bool host_has_interface(const std::string& name_or_address) {
  if (if_nametoindex(name_or_address.c_str()) != 0) return true;
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) return true;  // cannot tell: leave it to Cyclone
  bool found = false;
  for (ifaddrs* a = list; a != nullptr && !found; a = a->ifa_next) {
    if (a->ifa_addr == nullptr || (a->ifa_addr->sa_family != AF_INET && a->ifa_addr->sa_family != AF_INET6)) continue;
    std::array<char, NI_MAXHOST> host{};
    const socklen_t len = a->ifa_addr->sa_family == AF_INET ? sizeof(sockaddr_in) : sizeof(sockaddr_in6);
    if (getnameinfo(a->ifa_addr, len, host.data(), host.size(), nullptr, 0, NI_NUMERICHOST) == 0)
      found = name_or_address == host.data();
  }
  freeifaddrs(list);
  return found;
}

// The interfaces a <Domain> names: Interfaces/NetworkInterface (name= or address=, or
// autodetermine="true") or the older NetworkInterfaceAddress. Problems for the missing ones.
bool check_interfaces(const Tree& t, std::size_t domain, std::vector<std::string>& problems) {
  bool named = false;
  auto need = [&](const std::string& what) {
    named = true;
    if (!what.empty() && !host_has_interface(what))
      problems.push_back("names network interface '" + what + "', which this host does not have");
  };
  for (const std::size_t g : children(t, domain, "General")) {
    for (const std::size_t list : children(t, g, "Interfaces"))
      for (const std::size_t ni : children(t, list, "NetworkInterface")) {
        const Node& n = t.nodes[ni - 1];
        const auto auto_it = n.attrs.find("autodetermine");
        if (auto_it != n.attrs.end() && iequals(trimmed(auto_it->second), "true")) named = true;
        for (const char* key : {"name", "address"})
          if (const auto it = n.attrs.find(key); it != n.attrs.end()) need(trimmed(it->second));
      }
    for (const std::size_t a : children(t, g, "NetworkInterfaceAddress")) {
      const std::string v = trimmed(t.nodes[a - 1].data);
      if (iequals(v, "auto")) named = true;
      else if (!v.empty()) need(v);
    }
  }
  return named;
}

struct LogCapture {
  std::mutex mutex;
  std::vector<std::string> lines;
};

void capture(void* ptr, const dds_log_data_t* d) {
  if ((d->priority & (DDS_LC_ERROR | DDS_LC_WARNING | DDS_LC_FATAL)) == 0) return;
  auto& c = *static_cast<LogCapture*>(ptr);
  const std::lock_guard<std::mutex> lock(c.mutex);
  c.lines.push_back(trimmed(std::string(d->message, d->size)));
}

}  // namespace

std::string read_profile_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read network profile '" + path + "'");
  // Read in blocks up to one byte past the limit: a 1 KB profile does not cost a zeroed 1 MiB
  // buffer (it did, which was most of fuzz_dds_profile's time).
  std::string xml;
  std::array<char, 16384> block{};
  while (xml.size() <= kMaxProfileBytes && in.read(block.data(), block.size()).gcount() > 0)
    xml.append(block.data(), static_cast<std::size_t>(in.gcount()));
  if (xml.size() > kMaxProfileBytes) throw std::runtime_error("network profile '" + path + "' is larger than 1 MiB");
  if (xml.rfind("<?xml", 0) == 0) {
    const auto end = xml.find("?>");
    xml = end == std::string::npos ? std::string() : xml.substr(end + 2);
  }
  return xml;
}

std::vector<std::string> check_profile_xml(const std::string& xml, std::uint32_t domain_id) {
  if (trimmed(xml).empty()) return {"is empty (Cyclone DDS would fall back to every interface and multicast)"};
  const Tree t = parse(xml);
  if (!t.error.empty()) return {"is not well-formed XML: " + t.error};
  const std::vector<std::size_t> roots = children(t, 0, "CycloneDDS");
  if (roots.size() != 1 || std::count_if(t.nodes.begin(), t.nodes.end(), [](const Node& n) { return n.parent == 0; }) != 1)
    return {"is not a Cyclone DDS profile (its root element must be <CycloneDDS>)"};
  std::vector<std::string> problems;
  std::vector<std::string> ids;
  bool found = false;
  for (const std::size_t d : children(t, roots.front(), "Domain")) {
    const Node& n = t.nodes[d - 1];
    const auto id = n.attrs.find("id");
    ids.push_back(id == n.attrs.end() ? "any" : id->second);
    if (!domain_applies(n, domain_id)) continue;
    found = true;
    if (!check_interfaces(t, d, problems))
      problems.push_back("its <Domain> for domain " + std::to_string(domain_id) +
                         " names no network interface (General/Interfaces/NetworkInterface); Cyclone DDS would "
                         "use every interface");
  }
  if (!found) {
    std::string list;
    for (const auto& i : ids) list += (list.empty() ? "" : ", ") + i;
    problems.push_back("has no <Domain> for domain " + std::to_string(domain_id) + " (its domains: " +
                       (list.empty() ? "none" : list) + ")");
  }
  return problems;
}

std::vector<std::string> probe_domain_config(std::uint32_t domain_id, const std::string& config_string) {
  LogCapture log;
  dds_set_log_sink(&capture, &log);
  const dds_entity_t domain = dds_create_domain(domain_id, config_string.c_str());
  dds_set_log_sink(nullptr, nullptr);
  if (domain > 0) (void)dds_delete(domain);
  std::vector<std::string> problems;
  for (const auto& line : log.lines) problems.push_back("Cyclone DDS: " + line);
  if (domain < 0)
    problems.push_back(std::string("Cyclone DDS cannot create domain ") + std::to_string(domain_id) +
                       " with it: " + dds_strretcode(domain));
  return problems;
}

}  // namespace torsion::daemon::dds
