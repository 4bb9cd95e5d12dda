// SPDX-License-Identifier: Apache-2.0
#include "access.hpp"

#include <algorithm>

namespace torsion::tools::web {
namespace {

// The value of `key` in "a=1&key=v&b": the first occurrence, not URL-decoded (tokens are limited
// to unreserved characters, options.cpp, so they never need encoding).
std::string_view query_value(std::string_view query, std::string_view key) {
  while (!query.empty()) {
    const auto amp = query.find('&');
    const std::string_view pair = query.substr(0, amp);
    if (pair.size() > key.size() && pair.substr(0, key.size()) == key && pair[key.size()] == '=')
      return pair.substr(key.size() + 1);
    if (amp == std::string_view::npos) break;
    query.remove_prefix(amp + 1);
  }
  return {};
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

std::string_view cookie_value(std::string_view cookies, std::string_view name) {
  while (!cookies.empty()) {
    const auto semi = cookies.find(';');
    const std::string_view pair = trim(cookies.substr(0, semi));
    if (pair.size() > name.size() && pair.substr(0, name.size()) == name && pair[name.size()] == '=')
      return pair.substr(name.size() + 1);
    if (semi == std::string_view::npos) break;
    cookies.remove_prefix(semi + 1);
  }
  return {};
}

}  // namespace

std::string_view target_path(std::string_view target) noexcept {
  return target.substr(0, target.find('?'));
}

std::string presented_token(std::string_view target, std::string_view authorization, std::string_view cookie) {
  if (const auto q = target.find('?'); q != std::string_view::npos) {
    const auto v = query_value(target.substr(q + 1), "token");
    if (!v.empty()) return std::string(v);
  }
  constexpr std::string_view kBearer = "Bearer ";
  if (authorization.substr(0, kBearer.size()) == kBearer) return std::string(trim(authorization.substr(kBearer.size())));
  return std::string(cookie_value(cookie, kTokenCookie));
}

bool token_matches(std::string_view expected, std::string_view presented) noexcept {
  // Runs over the presented token whatever matches, so timing reveals at most its length.
  unsigned diff = expected.size() == presented.size() ? 0U : 1U;
  for (std::size_t i = 0; i < presented.size(); ++i) {
    const char e = expected.empty() ? '\0' : expected[i % expected.size()];
    diff |= static_cast<unsigned>(static_cast<unsigned char>(e) ^ static_cast<unsigned char>(presented[i]));
  }
  return diff == 0U && !expected.empty();
}

bool origin_allowed(std::string_view origin, std::string_view host, const std::vector<std::string>& allowed) {
  if (origin.empty()) return true;
  if (origin == "http://" + std::string(host) || origin == "https://" + std::string(host)) return true;
  return std::find(allowed.begin(), allowed.end(), origin) != allowed.end();
}

}  // namespace torsion::tools::web
