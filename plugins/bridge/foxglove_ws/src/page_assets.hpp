#pragma once
// The operator page's files (plugins/bridge/foxglove_ws/page), compiled in by CMake.
#include <string_view>

namespace onestack::plugins::foxglove_ws {

struct PageAsset {
  std::string_view path;  // "/index.html"
  std::string_view content_type;
  std::string_view body;
};

// The file served at `path`, or null.
const PageAsset* find_page_asset(std::string_view path);

}  // namespace onestack::plugins::foxglove_ws
