#pragma once
// VisualizeOption: `--visualize` and `--realtime-scale X` of the live programs
// (kneesim-laxity, -cmc, -loading, -gait). Without the flag observer() is
// empty: the studies call nothing per window and no viewer code runs. With it,
// the display and the visualizer program are checked before any work (a
// missing display is bad input, exit 2) and the first frame of a model opens
// a window on it (KneeSim::viewer, ViewerWindow.h), paced at the chosen scale
// (ViewerWindow::frame).
#include "kneesim/StudyRun.h"

#include <CLI/CLI.hpp>

#include <memory>
#include <string>

namespace kneesim {
class LiveViewer;
}

namespace kneesim::program {

class VisualizeOption {
public:
    VisualizeOption();
    ~VisualizeOption();
    /// Adds --visualize and --realtime-scale to the app.
    void declare(CLI::App& app);
    bool enabled() const { return enabled_; }
    /// After parsing: checks the display (InputError naming --visualize) and
    /// returns the frame observer, or an empty one without --visualize.
    FrameObserver observer(const std::string& title);
    /// Close the window (before the model it shows is destroyed, e.g. between
    /// the loading study's conditions).
    void close();

private:
    bool enabled_ = false;
    double realTimeScale_ = 1;
    std::unique_ptr<LiveViewer> viewer_;
};

}  // namespace kneesim::program
