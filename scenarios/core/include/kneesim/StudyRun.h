#pragma once
// What every study's run() shares (KneeSim::scenarios): a stop request it polls
// between units of work (load steps, report intervals, CMC windows), and how a
// run ended, so a writer can write whatever exists.
//   - A program (scenarios/programs/program) owns the flag, sets it from a signal
//     handler, and passes its address; a library never installs handlers.
//   - interrupted: the stop request was seen; the result holds the work done
//     before it (the unit in progress is finished or dropped, never half-kept).
//   - failure: a run-time failure (not bad input: that is kneesim::InputError,
//     thrown before any work), with the simulated time where it has one.
#include <atomic>
#include <functional>
#include <limits>
#include <string>

namespace SimTK {
class State;
}

namespace kneesim {

class KneeModel;

/// Optional per-frame observer of a study (e.g. a live 3-D view: viewer/): the
/// model the run built and a state of it (after every CMC window, every
/// equilibrium of a load step). Absent (the default), nothing is called.
using FrameObserver = std::function<void(const KneeModel&, const SimTK::State&)>;

/// A possibly absent stop request; cheap to copy, polled between units of work.
class StopToken {
public:
    StopToken() = default;
    explicit StopToken(const std::atomic<bool>* flag) : flag_(flag) {}
    bool requested() const { return flag_ && flag_->load(std::memory_order_relaxed); }
    const std::atomic<bool>* flag() const { return flag_; }

private:
    const std::atomic<bool>* flag_ = nullptr;
};

/// Why a study stopped before its end.
struct StudyFailure {
    double time_s = std::numeric_limits<double>::quiet_NaN();  ///< simulated time, NaN if none applies
    std::string cause;
};

/// How a run ended: completed (neither flag), interrupted, or failed.
struct StudyOutcome {
    bool interrupted = false;
    bool failed = false;
    StudyFailure failure;  ///< meaningful when failed
};

}  // namespace kneesim
