#pragma once
// Library version, for programs that print it and for consumers that check it.
#include <string>

namespace kneesim {
/// "major.minor.patch" of the installed knee_plugin library.
std::string version();
}  // namespace kneesim
