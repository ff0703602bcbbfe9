#pragma once
// StopSignal: SIGINT and SIGTERM turned into a request to stop at the next
// safe point (the end of a CMC window, a laxity load test, an envelope angle).
// The handler only stores the signal number in a lock-free atomic, which is
// async-signal-safe; the program's loop polls it. The handler is installed with
// SA_RESETHAND: a second Ctrl-C gets the default action and ends the process at
// once (its results then stay in the clearly named OUT.partial-<pid> folder).
// A signal already ignored when the program starts (a background job of a
// non-interactive shell, nohup) stays ignored.
#include <atomic>
#include <csignal>
#include <stdexcept>

namespace kneesim::program {

/// Thrown at a safe point after a stop signal (ProgramRun::stopIfRequested);
/// runMain catches it, so code between the throw and main writes what exists.
class Interrupted : public std::runtime_error {
public:
    explicit Interrupted(int signal);
    int signal() const { return signal_; }

private:
    int signal_;
};

/// The signal that asked to stop (SIGINT, SIGTERM), or 0.
int stopSignal();
/// The same as a flag for kneesim::StopToken (the studies poll it between
/// load steps and CMC windows); it stays valid for the life of the program.
const std::atomic<bool>* stopRequestedFlag();

/// While alive: SIGINT and SIGTERM (unless ignored) set the stop flag instead
/// of ending the process. The destructor puts the previous handlers back and clears the flag.
class StopSignalGuard {
public:
    StopSignalGuard();
    ~StopSignalGuard();
    StopSignalGuard(const StopSignalGuard&) = delete;
    StopSignalGuard& operator=(const StopSignalGuard&) = delete;

private:
    struct sigaction previousInt_ {
    }, previousTerm_{};
};

}  // namespace kneesim::program
