#include "program/StopSignal.h"

#include <atomic>
#include <cstring>
#include <string>

namespace kneesim::program {

namespace {
std::atomic<int> g_stopSignal{0};
// The same event as a flag the studies poll (kneesim::StopToken).
std::atomic<bool> g_stopRequested{false};
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs a lock-free atomic");
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler needs a lock-free atomic");

extern "C" void onStopSignal(int signal) {
    g_stopSignal.store(signal, std::memory_order_relaxed);
    g_stopRequested.store(true, std::memory_order_relaxed);
}

const char* signalName(int signal) {
    switch (signal) {
        case SIGINT:
            return "SIGINT";
        case SIGTERM:
            return "SIGTERM";
        default:
            return "a signal";
    }
}
}  // namespace

Interrupted::Interrupted(int signal)
    : std::runtime_error(std::string("interrupted by ") + signalName(signal)), signal_(signal) {}

int stopSignal() {
    return g_stopSignal.load(std::memory_order_relaxed);
}

const std::atomic<bool>* stopRequestedFlag() {
    return &g_stopRequested;
}

StopSignalGuard::StopSignalGuard() {
    g_stopSignal.store(0);
    g_stopRequested.store(false);
    struct sigaction sa;
    std::memset(&sa, 0, sizeof sa);
    sa.sa_handler = onStopSignal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESETHAND;  // a second signal ends the process
    // A signal the parent set to be ignored (a shell's background job, nohup)
    // stays ignored, as for any well-behaved Unix program.
    sigaction(SIGINT, nullptr, &previousInt_);
    sigaction(SIGTERM, nullptr, &previousTerm_);
    if (previousInt_.sa_handler != SIG_IGN) sigaction(SIGINT, &sa, nullptr);
    if (previousTerm_.sa_handler != SIG_IGN) sigaction(SIGTERM, &sa, nullptr);
}

StopSignalGuard::~StopSignalGuard() {
    sigaction(SIGINT, &previousInt_, nullptr);
    sigaction(SIGTERM, &previousTerm_, nullptr);
    g_stopSignal.store(0);
    g_stopRequested.store(false);
}

}  // namespace kneesim::program
