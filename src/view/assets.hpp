#pragma once
// The page's files, embedded at build time (src/CMakeLists.txt runs
// cmake/embed_assets.cmake over third_party/uplot/ and src/view/web/ into
// view_assets.cpp): `biped view` needs nothing at run time but its binary.
#include <string>
#include <string_view>
#include <vector>

namespace biped::view::assets {

struct Asset {
  std::string_view name;  // the file's name ("uPlot.iife.min.js", "player.js")
  std::string text;       // its bytes
};

// Every embedded file, in the order of the build's list (the scripts in the order they run).
const std::vector<Asset>& all();
// The file called name; throws std::logic_error when the build did not embed it.
const std::string& get(std::string_view name);

}  // namespace biped::view::assets
