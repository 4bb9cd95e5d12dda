// SPDX-License-Identifier: Apache-2.0
#pragma once
// Shared by the libFuzzer targets and the mutation gtests of tests/fuzz: the property every
// config problem must have (its JSON pointer leads somewhere in the document), and a scratch
// directory for the file readers.

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "config/json_reader.hpp"

namespace torsion::fuzz {

// Splits an RFC 6901 pointer into unescaped tokens; nullopt when the syntax is broken (no
// leading '/', or '~' not followed by 0 or 1).
inline std::optional<std::vector<std::string>> pointer_tokens(std::string_view pointer) {
  std::vector<std::string> tokens;
  if (pointer.empty()) return tokens;
  if (pointer.front() != '/') return std::nullopt;
  std::string token;
  for (std::size_t i = 1; i <= pointer.size(); ++i) {
    if (i == pointer.size() || pointer[i] == '/') {
      tokens.push_back(token);
      token.clear();
      continue;
    }
    if (pointer[i] == '~') {
      if (i + 1 >= pointer.size() || (pointer[i + 1] != '0' && pointer[i + 1] != '1')) return std::nullopt;
      token += pointer[i + 1] == '0' ? '~' : '/';
      ++i;
      continue;
    }
    token += pointer[i];
  }
  return tokens;
}

// How many leading tokens of `tokens` name existing values of `doc` (objects by key, arrays by
// decimal index without leading zeros).
inline std::size_t resolved_depth(const nlohmann::json& doc, const std::vector<std::string>& tokens) {
  const nlohmann::json* at = &doc;
  std::size_t depth = 0;
  for (const std::string& t : tokens) {
    if (at->is_object()) {
      auto it = at->find(t);
      if (it == at->end()) break;
      at = &*it;
    } else if (at->is_array()) {
      if (t.empty() || t.size() > 18 || (t.size() > 1 && t[0] == '0') ||
          t.find_first_not_of("0123456789") != std::string::npos)
        break;
      const std::size_t index = std::stoull(t);
      if (index >= at->size()) break;
      at = &(*at)[index];
    } else {
      break;
    }
    ++depth;
  }
  return depth;
}

inline bool is_missing_key(const config::Problem& p) { return p.message.rfind("missing required key", 0) == 0; }

// The property of every reported problem, "" when it holds, else why not:
// - the pointer is well-formed;
// - a problem about a present value ("expected ...", "unknown key", ...) points at that value;
// - a problem about a key that is absent points at a key of an object that exists (its parent
//   resolves) — a missing required key or a semantic check of a default value;
// - "missing required key" may also sit one level deeper when its whole (optional) section is
//   absent: the grandparent resolves;
// - a key reported missing must really be absent.
inline std::string check_problem(const nlohmann::json& doc, const config::Problem& p) {
  const auto tokens = pointer_tokens(p.pointer);
  if (!tokens) return "malformed JSON pointer";
  const std::size_t depth = resolved_depth(doc, *tokens);
  const bool missing = is_missing_key(p);
  if (depth == tokens->size()) {
    if (missing) return "reported missing, but the key is present";
    return {};
  }
  if (p.message == "unknown key") return "unknown key reported at a pointer that does not resolve";
  if (p.message.rfind("expected", 0) == 0 && p.message.find(", got") != std::string::npos)
    return "a type/range problem at a pointer that does not resolve";
  if (depth + 1 == tokens->size()) return {};
  if (missing && depth + 2 == tokens->size()) return {};
  return "pointer resolves only " + std::to_string(depth) + " of " + std::to_string(tokens->size()) + " tokens";
}

// Checks every problem; returns the first violation as "pointer: message: why", or "".
// A missing key may also cascade: when a required object is missing (and reported so), the
// required keys inside it may be reported too.
inline std::string check_problems(const nlohmann::json& doc, const std::vector<config::Problem>& problems) {
  for (const auto& p : problems) {
    std::string why = check_problem(doc, p);
    if (!why.empty() && is_missing_key(p)) {
      const std::string parent = p.pointer.substr(0, p.pointer.rfind('/'));
      for (const auto& q : problems)
        if (q.pointer == parent && is_missing_key(q)) why.clear();
    }
    if (!why.empty()) return "'" + p.pointer + "': " + p.message + ": " + why;
  }
  return {};
}

// A per-process scratch directory, removed at exit.
class ScratchDir {
 public:
  ScratchDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "torsion-fuzz-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) std::perror("mkdtemp");
    dir_ = pattern;
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  [[nodiscard]] const std::filesystem::path& path() const noexcept { return dir_; }
  // Writes `bytes` to `name` inside the directory and returns its path.
  std::string write(const std::string& name, const void* bytes, std::size_t size) const {
    const std::filesystem::path p = dir_ / name;
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out.write(static_cast<const char*>(bytes), static_cast<std::streamsize>(size));
    return p.string();
  }

 private:
  std::filesystem::path dir_;
};

}  // namespace torsion::fuzz
