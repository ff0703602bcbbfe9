#pragma once
// ScreenGrab (program layer: it starts processes): the X screen of a display
// as a PNG, with x11-apps' xwd and ImageMagick's convert (Debian paths, called
// by full path from argument vectors, no shell). Written atomically: the PNG
// appears whole or not at all.
#include <string>

namespace kneesim::program {

/// Grab the root window of `display` (e.g. ":3") into `pngPath`. Returns false
/// with `error` saying which step failed and why.
bool grabScreen(const std::string& display, const std::string& pngPath, std::string& error);

}  // namespace kneesim::program
