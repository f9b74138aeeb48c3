// The studio page embedded in the binary (web/, embedded by cmake/embed_web.cmake): the only files the server
// answers. Paths are looked up exactly; nothing is ever read from the file system.
#pragma once
#include <optional>
#include <string>
#include <vector>

namespace vh::serve {

struct WebAsset {
    const std::string* content = nullptr;
    std::string mime;
};

// The embedded file at `path` ("/js/app.js"), or nullopt: no file system path, no "..", no other name is served.
std::optional<WebAsset> web_asset(const std::string& path);
// The paths of every embedded file ("/index.html", "/js/app.js", ...), sorted.
std::vector<std::string> web_asset_paths();
// index.html for one run: the token in a meta tag and the script URLs, the module files mapped to URLs carrying
// the token (an import map, so every module request carries it), `nonce` on the inline import map.
std::string studio_index_html(const std::string& token, const std::string& nonce);
// The Content-Security-Policy of the page: scripts from the server and the nonce only, no other origin.
std::string content_security_policy(const std::string& nonce);

}  // namespace vh::serve
