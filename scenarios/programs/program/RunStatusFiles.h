#pragma once
// RunStatusFiles: how a run ended, written into its results folder so that the
// folder says so itself (an interrupted or failed run's folder is never
// mistaken for a complete one):
//   - run.json: program, outcome ("succeeded", "failed", "bad input",
//     "interrupted"), the signal, exit code, failures and warnings;
//   - summary.json, if the program wrote one: the same fields added under
//     "run_status" (existing keys untouched);
//   - summary.md, if written: a status line after its title.
// Write errors throw std::runtime_error naming the file.
#include "program/ExitCode.h"

#include <filesystem>
#include <string>
#include <vector>

namespace kneesim::program {

struct RunStatus {
    std::string program;
    RunOutcome outcome = RunOutcome::Succeeded;
    int signal = 0;  ///< SIGINT / SIGTERM for an interrupted run
    int exitCode = 0;
    std::vector<std::string> failures, warnings;
};

/// "succeeded", "failed", "bad input", "interrupted by SIGINT", ...
std::string describe(const RunStatus& status);

/// Write run.json and stamp summary.json / summary.md in `folder`.
void writeRunStatus(const std::filesystem::path& folder, const RunStatus& status);

}  // namespace kneesim::program
