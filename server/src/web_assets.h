#pragma once
// The web page's files, embedded into bassod at build time (cmake/embed_web.cmake over the list
// BASSO_WEB_FILES in server/CMakeLists.txt). That list is the allow-list: a request path is
// only ever compared with these names, never joined into a file-system path.

#include <span>
#include <string_view>

namespace basso::server {

struct WebAsset {
  std::string_view name;     // path under /web/, e.g. "app.js", "vendor/three.module.min.js"
  std::string_view content;  // the file's bytes
  std::string_view etag;     // quoted: the first 16 hex digits of the file's SHA-256
};

std::span<const WebAsset> web_assets();

}  // namespace basso::server
