#include "program/VisualizeOption.h"

#include "program/NumericOption.h"

#include "kneesim/ViewerWindow.h"

namespace kneesim::program {

VisualizeOption::VisualizeOption() = default;
VisualizeOption::~VisualizeOption() = default;

void VisualizeOption::declare(CLI::App& app) {
    app.add_flag("--visualize", enabled_,
                 "show the run as it goes in Simbody's Visualizer (needs an X display and simbody-visualizer)");
    app.add_option("--realtime-scale", realTimeScale_,
                   "with --visualize: simulated seconds per real second (1: real time; a run slower than that is "
                   "never held back)")
        ->capture_default_str()
        ->check(FiniteRange(1e-3, 1e3));
}

FrameObserver VisualizeOption::observer(const std::string& title) {
    if (!enabled_) return {};
    checkCanVisualize("--visualize");
    ViewerOptions o;
    o.title = title;
    o.realTimeScale = realTimeScale_;
    viewer_ = std::make_unique<LiveViewer>(o);
    LiveViewer* v = viewer_.get();
    return [v](const KneeModel& m, const SimTK::State& s) { v->frame(m, s); };
}

void VisualizeOption::close() {
    if (viewer_) viewer_->close();
}

}  // namespace kneesim::program
