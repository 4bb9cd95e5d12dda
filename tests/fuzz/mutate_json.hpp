// SPDX-License-Identifier: Apache-2.0
#pragma once
// Structured mutations of a JSON document for the config mutation tests: delete a key or element,
// swap a value's type, push a number out of range, add an unknown key, grow or empty an array,
// mangle a string. Deterministic for a given generator state.

#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace torsion::fuzz {

using nlohmann::json;

inline void collect_pointers(const json& j, const json::json_pointer& at, std::vector<json::json_pointer>& out) {
  out.push_back(at);
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) collect_pointers(it.value(), at / it.key(), out);
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) collect_pointers(j[i], at / i, out);
  }
}

inline json nested_array(int depth) {
  json j = json::array();
  for (int i = 0; i < depth; ++i) j = json::array({j});
  return j;
}

// A value of any JSON type, biased to edge cases.
inline json random_value(std::mt19937_64& rng) {
  switch (rng() % 24) {
    case 0: return nullptr;
    case 1: return true;
    case 2: return false;
    case 3: return 0;
    case 4: return -1;
    case 5: return 1;
    case 6: return 0.5;
    case 7: return -1e308;
    case 8: return 1e308;
    case 9: return 5e-324;
    case 10: return std::int64_t{9007199254740993};
    case 11: return std::numeric_limits<std::uint64_t>::max();
    case 12: return std::numeric_limits<std::int64_t>::min();
    case 13: return 2147483648.0;
    case 14: return "";
    case 15: return "x";
    case 16: return std::string(5000, 'a');
    case 17: return "../../../etc/passwd";
    case 18: return "a/b~c*?[]";
    case 19: return "\xc3\xa9\xe2\x82\xac";
    case 20: return json::array();
    case 21: return json::array({1, "a", nullptr});
    case 22: return json::object();
    default: return nested_array(static_cast<int>(rng() % 64));
  }
}

inline json out_of_range(const json& number, std::mt19937_64& rng) {
  const double v = number.get<double>();
  switch (rng() % 10) {
    case 0: return -v;
    case 1: return v * 1e6;
    case 2: return v + 0.5;
    case 3: return 0;
    case 4: return v - 1;
    case 5: return v + 1;
    case 6: return v * 2;
    case 7: return v / 3;
    case 8: return std::numeric_limits<double>::max();
    default: return -std::numeric_limits<double>::denorm_min();
  }
}

inline std::string random_key(std::mt19937_64& rng) {
  static const char* const kKeys[] = {"unknown", "comment", "x_comment", "a/b", "~", "~1", "", "name",
                                      "options", "sources", "log_level", "\xc3\xa9", "_comment",
                                      "capacity", "gearbox"};
  return kKeys[rng() % (sizeof(kKeys) / sizeof(kKeys[0]))];
}

inline std::string mangle_string(const std::string& s, std::mt19937_64& rng) {
  switch (rng() % 7) {
    case 0: return "";
    case 1: return s + s;
    case 2: return s.empty() ? s : s.substr(0, rng() % s.size());
    case 3: return s + "/../x";
    case 4: return std::string(300 + rng() % 5000, s.empty() ? 'q' : s[0]);
    case 5: return s + std::string(1, static_cast<char>(rng() % 256));
    default: return s + "*";
  }
}

// Applies one mutation somewhere in `doc` (never replaces the root itself).
inline void mutate_once(json& doc, std::mt19937_64& rng) {
  std::vector<json::json_pointer> at;
  collect_pointers(doc, json::json_pointer(), at);
  const json::json_pointer p = at[rng() % at.size()];
  json& v = doc[p];
  const bool is_root = p.empty();
  switch (rng() % 6) {
    case 0:  // delete
      if (!is_root) {
        json& parent = doc[p.parent_pointer()];
        if (parent.is_object()) parent.erase(p.back());
        else parent.erase(std::stoul(p.back()));
        return;
      }
      break;
    case 1:  // type swap
      if (!is_root) {
        v = random_value(rng);
        return;
      }
      break;
    case 2:
      if (v.is_number()) {
        v = out_of_range(v, rng);
        return;
      }
      break;
    case 3:
      if (v.is_object()) {
        v[random_key(rng)] = random_value(rng);
        return;
      }
      break;
    case 4:
      if (v.is_array()) {
        if (!v.empty() && rng() % 2) v.push_back(v[rng() % v.size()]);  // duplicates: names clash
        else if (rng() % 2) v.push_back(random_value(rng));
        else v = json::array();
        return;
      }
      break;
    default:
      if (v.is_string()) {
        v = mangle_string(v.get<std::string>(), rng);
        return;
      }
      break;
  }
  if (!is_root) v = random_value(rng);  // the chosen operation did not fit this value
}

// Byte-level damage to a text: flips, insertions, deletions, truncation.
inline std::string mutate_bytes(std::string text, std::mt19937_64& rng) {
  const int n = 1 + static_cast<int>(rng() % 4);
  for (int i = 0; i < n && !text.empty(); ++i) {
    const std::size_t pos = rng() % text.size();
    switch (rng() % 5) {
      case 0: text[pos] = static_cast<char>(rng() % 256); break;
      case 1: text.insert(pos, 1, "{}[]\",:0-eE.\\ntf"[rng() % 16]); break;
      case 2: text.erase(pos, 1 + rng() % 8); break;
      case 3: text.resize(pos); break;
      default: text[pos] = static_cast<char>(text[pos] ^ (1 << (rng() % 8))); break;
    }
  }
  return text;
}

}  // namespace torsion::fuzz
