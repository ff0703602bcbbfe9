#include "kneesim/Replay.h"

#include <algorithm>
#include <chrono>
#include <thread>

namespace kneesim {

void runReplay(ViewerWindow& window, const StatesReplay& track, const ReplayOptions& options,
               const std::atomic<bool>& stop) {
    using namespace replay_ids;
    using Clock = std::chrono::steady_clock;
    SimTK::Visualizer& viz = window.visualizer();
    SimTK::Array_<std::pair<SimTK::String, int>> items;
    items.push_back({"Play / pause (space)", kPlayPause});
    items.push_back({"Step forward (right arrow)", kStepForward});
    items.push_back({"Step back (left arrow)", kStepBack});
    items.push_back({"Restart", kRestart});
    items.push_back({"Loop on / off", kLoop});
    viz.addMenu("Replay", kMenu, items);
    viz.addSlider("Speed", kSpeedSlider, 0.05, 10, options.speed);
    const double t0 = track.startTime(), t1 = track.endTime();
    viz.addSlider("Time", kTimeSlider, t0, std::max(t1, t0 + 1e-9), t0);
    auto* silo = new SimTK::Visualizer::InputSilo;  // the Visualizer owns it
    viz.addInputListener(silo);

    SimTK::State s = window.scene().model().initialState();
    bool playing = options.play, loop = options.loop;
    double speed = options.speed, t = t0;
    int shown = -1;
    auto last = Clock::now();
    const auto framePeriod = std::chrono::milliseconds(33);  // ~30 frames per second
    while (!stop.load()) {
        int which = 0, item = 0;
        unsigned key = 0, modifiers = 0;
        SimTK::Real value = 0;
        int step = 0;
        while (silo->takeMenuPick(which, item)) {
            if (item == kPlayPause) playing = !playing;
            if (item == kStepForward) step = 1;
            if (item == kStepBack) step = -1;
            if (item == kRestart) t = t0;
            if (item == kLoop) loop = !loop;
        }
        while (silo->takeKeyHit(key, modifiers)) {
            if (key == ' ') playing = !playing;
            if (key == SimTK::Visualizer::InputListener::KeyRightArrow) step = 1;
            if (key == SimTK::Visualizer::InputListener::KeyLeftArrow) step = -1;
        }
        while (silo->takeSliderMove(which, value)) {
            if (which == kSpeedSlider) speed = value;
            if (which == kTimeSlider) t = value;
        }
        const auto now = Clock::now();
        const double dt = std::chrono::duration<double>(now - last).count();
        last = now;
        if (step != 0) {  // one row; stepping pauses
            playing = false;
            const int f = std::clamp(track.rowAtOrBefore(t) + step, 0, track.numRows() - 1);
            t = track.time(f);
        } else if (playing) {
            t += dt * speed;
            if (t > t1) {
                if (loop) {
                    t = t0;
                } else {
                    t = t1;
                    playing = false;
                }
            }
        }
        const int f = track.rowAtOrBefore(t);
        if (f != shown) {
            track.apply(f, s);
            window.draw(s);
            viz.setSliderValue(kTimeSlider, track.time(f));
            shown = f;
        }
        std::this_thread::sleep_for(framePeriod);
    }
}

}  // namespace kneesim
