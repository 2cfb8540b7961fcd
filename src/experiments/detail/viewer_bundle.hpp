#pragma once
// The viewer page around its embedded data, generated at build time by viewer/build.mjs (three.js
// and viewer/src bundled by esbuild) into the build folder. Only built when the npm packages are.

#include <string>

namespace reachcast::detail {

/// The page up to the data (markup and style, inside the data's <script> element).
std::string viewer_page_head();
/// The page after the data (the bundled viewer script).
std::string viewer_page_tail();

}  // namespace reachcast::detail
