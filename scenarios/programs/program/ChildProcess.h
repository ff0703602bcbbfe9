#pragma once
// ChildProcess (program layer only; libraries never start processes): run a
// program from an argument vector with posix_spawn, no shell, so every
// argument reaches the child verbatim (spaces, quotes, `$(...)` included).
// The child's stderr is captured for the caller to report; its stdout goes to
// the parent's stdout, or to /dev/null.
#include <string>
#include <vector>

namespace kneesim::program {

struct ChildResult {
    bool started = false;  ///< false: the program could not be started (see error)
    int exitCode = -1;     ///< the child's exit status, if it exited
    int signal = 0;        ///< the signal that ended it, if one did
    std::string stderrText;
    std::string error;  ///< why it could not be started or waited for
    bool succeeded() const { return started && signal == 0 && exitCode == 0; }
};

/// argv[0] is the program: an absolute or relative path (no PATH search).
ChildResult runChildProcess(const std::vector<std::string>& argv, bool discardStdout = false);

}  // namespace kneesim::program
