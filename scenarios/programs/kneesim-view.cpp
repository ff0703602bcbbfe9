// kneesim-view: replay a results folder in Simbody's Visualizer (viewer/Replay.h).
//   kneesim-view results/cmc_knee_flexion                 # play, pause, step, speed: the Replay menu and sliders
//   kneesim-view results/gait/intact --speed 0.25
//   kneesim-view results/cmc_knee_flexion --snapshot view.png --time 1.0   # one frame to a PNG, then exit
// The folder's states.sto (or the one states.sto of its subfolders) and the
// model its summary.json names (or --model). Exit codes: 0 done, 1 the snapshot
// could not be grabbed, 2 bad input (no such folder, no states.sto, no model,
// no display), 130/143 interrupted.
#include "kneesim/GaitStudy.h"
#include "kneesim/InputError.h"
#include "kneesim/KneeModel.h"
#include "kneesim/ModelFile.h"
#include "kneesim/ModelOverride.h"
#include "kneesim/Replay.h"
#include "kneesim/StatesReplay.h"
#include "kneesim/ViewerWindow.h"
#include "program/ExitCode.h"
#include "program/NumericOption.h"
#include "program/ProgramRun.h"
#include "program/ScreenGrab.h"
#include "program/StopSignal.h"
#include "program/ViewFolder.h"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

using namespace kneesim;

int main(int argc, char** argv) {
    CLI::App app{"kneesim-view: replay a kneesim results folder (states.sto) in Simbody's Visualizer"};
    std::string folder, modelFile, statesFile, snapshot;
    double speed = 1, grabDelay_s = 3;
    std::optional<double> time_s;
    bool noLoop = false, paused = false;
    app.add_option("RESULTS_DIR", folder, "a results folder with states.sto (kneesim-cmc, -loading, -gait)")
        ->required();
    app.add_option("--model", modelFile, "model file (TOML); default: the one the folder's summary.json names");
    app.add_option("--states", statesFile, "states table to play; default: RESULTS_DIR's states.sto");
    app.add_option("--speed", speed, "simulated seconds per real second")
        ->capture_default_str()
        ->check(program::FiniteRange(0.01, 100.0));
    app.add_flag("--no-loop", noLoop, "stop at the end instead of starting over");
    app.add_flag("--paused", paused, "start paused at the first frame");
    app.add_option("--snapshot", snapshot, "draw one frame, save the screen as this PNG (xwd + convert), exit");
    app.add_option("--time", time_s, "time of the snapshot frame (s); default: the first row")
        ->check(program::FiniteRange(-1e6, 1e6));
    app.add_option("--grab-delay", grabDelay_s, "seconds to let the window draw before the snapshot")
        ->capture_default_str()
        ->check(program::FiniteRange(0.1, 60.0));
    return program::runMain(
        "kneesim-view", app, argc, argv, folder, program::OutputKind::InPlace, [&](program::ProgramRun& run) {
            const std::atomic<bool>& stop = *program::stopRequestedFlag();
            const program::ViewFolder vf = program::resolveViewFolder(folder, modelFile, statesFile);
            // The model the run used: its file and the changes its summary records
            // (none with --model, which names the model to draw as it is).
            const ModelChanges changes = (modelFile.empty() && !vf.summaryFile.empty())
                                             ? readRecordedModelChanges(vf.summaryFile)
                                             : ModelChanges{};
            KneeModel model(loadChangedModel(vf.modelFile, nullptr, changes, vf.summaryFile + ": model_changes"));
            model.matter().setShowDefaultGeometry(false);  // Simbody's frame sketches; the scene draws the bodies
            // A gait knee's run: its trial's GRF, drawn as the live view draws it.
            // A trial that cannot be read any more only loses the arrows.
            if (!vf.summaryFile.empty()) {
                try {
                    const int n = addRecordedGaitLoads(vf.summaryFile, model);
                    if (n > 0) std::fprintf(stderr, "drawing the trial's %d external load(s)\n", n);
                } catch (const std::exception& e) {
                    run.warn(std::string("the run's external loads are not drawn: ") + e.what());
                }
            }
            const StatesReplay track(model, vf.statesFile, StatesReplay::Coverage::AnyCoordinate);
            ViewerOptions vo;
            vo.title = "kneesim-view " + folder;
            vo.plainBackground = !snapshot.empty();
            ViewerWindow window(model, vo, "kneesim-view");
            std::fprintf(stderr, "replaying %s (%d rows, %.3f to %.3f s) on %s\n", vf.statesFile.c_str(),
                         track.numRows(), track.startTime(), track.endTime(), vf.modelFile.c_str());
            if (!snapshot.empty()) {
                SimTK::State s = model.initialState();
                track.apply(track.rowAtOrBefore(time_s.value_or(track.startTime())), s);
                // The GUI process draws asynchronously: keep handing it the frame.
                const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(grabDelay_s);
                while (std::chrono::steady_clock::now() < end && !stop.load()) {
                    window.draw(s);
                    std::this_thread::sleep_for(std::chrono::milliseconds(200));
                }
                std::string error;
                if (!program::grabScreen(std::getenv("DISPLAY"), snapshot, error)) return run.fail(error);
                std::printf("wrote %s (t = %.4f s)\n", snapshot.c_str(), s.getTime());
                return;
            }
            ReplayOptions ro;
            ro.speed = speed;
            ro.loop = !noLoop;
            ro.play = !paused;
            runReplay(window, track, ro, stop);  // a stop request ends it: exit 130/143
        });
}
