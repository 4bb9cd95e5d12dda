// SPDX-License-Identifier: Apache-2.0
#include "static_files.hpp"

namespace torsion::tools::web {

std::optional<std::string> resolve_static(std::string_view www_dir, std::string_view path) {
  if (path == "/") path = "/index.html";
  if (path.size() < 2 || path.front() != '/') return std::nullopt;
  char previous = '/';
  for (const char c : path.substr(1)) {
    const bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
                       c == '_' || c == '.' || c == '/';
    // A '.' or '/' right after '/' would allow "..", hidden files and empty segments.
    if (!plain || (previous == '/' && (c == '.' || c == '/'))) return std::nullopt;
    previous = c;
  }
  if (previous == '/') return std::nullopt;
  return std::string(www_dir) + std::string(path);
}

std::string_view mime_type(std::string_view file) {
  const auto dot = file.rfind('.');
  const std::string_view ext = dot == std::string_view::npos ? std::string_view() : file.substr(dot + 1);
  if (ext == "html") return "text/html; charset=utf-8";
  if (ext == "js") return "text/javascript; charset=utf-8";
  if (ext == "css") return "text/css; charset=utf-8";
  if (ext == "json") return "application/json";
  if (ext == "png") return "image/png";
  if (ext == "svg") return "image/svg+xml";
  return "application/octet-stream";
}

}  // namespace torsion::tools::web
