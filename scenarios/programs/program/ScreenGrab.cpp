#include "program/ScreenGrab.h"

#include "program/ChildProcess.h"

#include <filesystem>
#include <system_error>
#include <unistd.h>

namespace kneesim::program {

namespace {
const char* const kXwd = "/usr/bin/xwd";          // Debian x11-apps
const char* const kConvert = "/usr/bin/convert";  // Debian imagemagick (NOTES.md: by full path)

std::string describe(const ChildResult& r) {
    std::string why = !r.started ? r.error
                      : r.signal ? "killed by signal " + std::to_string(r.signal)
                                 : "exit code " + std::to_string(r.exitCode);
    if (!r.stderrText.empty()) why += ": " + r.stderrText;
    return why;
}
}  // namespace

bool grabScreen(const std::string& display, const std::string& pngPath, std::string& error) {
    namespace fs = std::filesystem;
    for (const char* tool : {kXwd, kConvert})
        if (!fs::exists(tool)) {
            error = std::string(tool) + " is missing (Debian: x11-apps, imagemagick)";
            return false;
        }
    const std::string stem = pngPath + ".partial-" + std::to_string(getpid());
    const std::string xwdFile = stem + ".xwd", pngFile = stem + ".png";
    ChildResult r = runChildProcess({kXwd, "-root", "-silent", "-display", display, "-out", xwdFile}, true);
    if (!r.succeeded()) {
        error = "xwd -root -display " + display + " failed (" + describe(r) + ")";
        return false;
    }
    r = runChildProcess({kConvert, "xwd:" + xwdFile, "png:" + pngFile}, true);
    std::error_code ec;
    fs::remove(xwdFile, ec);
    if (!r.succeeded()) {
        fs::remove(pngFile, ec);
        error = "convert of the screen grab to PNG failed (" + describe(r) + ")";
        return false;
    }
    fs::rename(pngFile, pngPath, ec);
    if (ec) {
        fs::remove(pngFile, ec);
        error = "cannot write " + pngPath + " (" + ec.message() + ")";
        return false;
    }
    return true;
}

}  // namespace kneesim::program
