#pragma once
// Replay: a StatesReplay (a recorded run's states) played in a ViewerWindow with the Visualizer's own
// controls. A "Replay" menu (play/pause, step forward, step back, restart, loop
// on/off), a "Speed" slider (simulated seconds per real second) and a "Time"
// slider (jump to a time); the space bar toggles play and the arrow keys step.
// Played frames are the track's rows; between rows the last one is shown.
#include "kneesim/StatesReplay.h"
#include "kneesim/ViewerWindow.h"

#include <atomic>

namespace kneesim {

struct ReplayOptions {
    double speed = 1;  ///< simulated s per real s
    bool loop = true;  ///< start over at the end (else pause)
    bool play = true;  ///< start playing (else paused at the first frame)
};

/// Runs until `stop` becomes true or the window goes away (then returns).
void runReplay(ViewerWindow& window, const StatesReplay& track, const ReplayOptions& options,
               const std::atomic<bool>& stop);

/// The menu and slider ids (for tests that feed an InputSilo).
namespace replay_ids {
constexpr int kMenu = 1, kSpeedSlider = 1, kTimeSlider = 2;
constexpr int kPlayPause = 1, kStepForward = 2, kStepBack = 3, kRestart = 4, kLoop = 5;
}  // namespace replay_ids

}  // namespace kneesim
