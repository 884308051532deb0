#pragma once
// The page's files, built in (embed_web.cmake writes web_assets.cpp).

#include <string_view>
#include <vector>

namespace mhm::dashboard {

struct WebAsset {
  std::string_view path;  // "/index.html"
  std::string_view type;  // Content-Type
  std::string_view content;
};

const std::vector<WebAsset>& web_assets();

}  // namespace mhm::dashboard
