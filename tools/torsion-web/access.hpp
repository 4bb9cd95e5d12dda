// SPDX-License-Identifier: Apache-2.0
#pragma once
// Who may read the page and the WebSocket. On 127.0.0.1 only local processes reach the port; on
// any other address a token is required (options.hpp), presented as `?token=` in the URL (the page
// and Foxglove Studio's connection URL), an `Authorization: Bearer` header, or the cookie the
// server sets when the page was loaded with a valid `?token=` (so the page's own scripts and its
// WebSocket carry it without putting it in every URL).
//
// Browsers let any web site open a WebSocket to 127.0.0.1, so the Origin header is checked too:
// a request from a browser page must come from this server's own origin or an --allow-origin.

#include <string>
#include <string_view>
#include <vector>

namespace torsion::tools::web {

inline constexpr std::string_view kTokenCookie = "torsion_token";

// What the request presented, from the target's query, the Authorization header or the Cookie
// header, in that order; "" when none.
[[nodiscard]] std::string presented_token(std::string_view target, std::string_view authorization,
                                          std::string_view cookie);
// Constant time in the presented token's content: the comparison does not leak a prefix.
[[nodiscard]] bool token_matches(std::string_view expected, std::string_view presented) noexcept;
// An absent Origin (Foxglove desktop, node clients, curl) is allowed; a browser's must be
// http(s)://<Host header> or one of `allowed`.
[[nodiscard]] bool origin_allowed(std::string_view origin, std::string_view host,
                                  const std::vector<std::string>& allowed);
// The request target without its query: "/app.js?token=x" -> "/app.js".
[[nodiscard]] std::string_view target_path(std::string_view target) noexcept;

}  // namespace torsion::tools::web
