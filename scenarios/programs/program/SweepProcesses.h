#pragma once
// SweepProcesses (program layer): a sweep's cases (SweepRunner.h) run as
// worker processes, each a program started from an argument vector with
// posix_spawn (ChildProcess.h, no shell). A case succeeds when its process
// exits 0; a process stopped by SIGINT/SIGTERM (exit 130/143 or the signal)
// is "interrupted" (not complete, run again by --resume); any other exit is a
// failure whose error is the process's last "error:" line (or its stderr's
// last line, or the exit status).
#include "kneesim/SweepRunner.h"

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace kneesim::program {

/// This program's own executable (/proc/self/exe), to start as a worker.
std::string selfExecutable();

/// The argument vector that runs one case into its folder.
using SweepCaseCommand =
    std::function<std::vector<std::string>(const SweepCase&, const std::filesystem::path& caseFolder)>;

/// An executor that starts `command(case, folder)` and waits for it.
SweepCaseExecutor processExecutor(SweepCaseCommand command);

/// The cores of this machine (at least 1): the default --jobs.
int defaultSweepJobs();

}  // namespace kneesim::program
