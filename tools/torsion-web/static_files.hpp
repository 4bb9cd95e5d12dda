// SPDX-License-Identifier: Apache-2.0
#pragma once
// Mapping a request path to a file of the page's folder. Only plain names below the folder are
// served (no "..", no hidden files, a small character set), so no request reaches another file.

#include <optional>
#include <string>
#include <string_view>

namespace torsion::tools::web {

// The file's path below `www_dir` ("/" is index.html), or nullopt when the path is not servable.
[[nodiscard]] std::optional<std::string> resolve_static(std::string_view www_dir, std::string_view path);
[[nodiscard]] std::string_view mime_type(std::string_view file);

}  // namespace torsion::tools::web
