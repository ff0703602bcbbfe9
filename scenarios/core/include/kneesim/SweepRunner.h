#pragma once
// SweepRunner: many independent runs of one study (a parameter sweep, a
// sensitivity analysis, a Monte Carlo set), knowing no study (KneeSim::scenarios):
//   - a case = an id (names its folder), model overrides (ModelOverride.h
//     text) and a study configuration (a name the study understands, e.g. a
//     loading condition);
//   - results: <folder>/cases/<id>/ per case, written by the case's executor so
//     that the folder appears complete or not at all (the program layer runs
//     each case as a child process whose own results folder is swapped into
//     place: RunFolder.h), and <folder>/manifest.json listing every case with
//     its status ("done", "resumed", "failed" with its error, "interrupted",
//     "not run"), rewritten atomically after every case;
//   - `jobs` cases at a time (threads that each wait for one executor call,
//     i.e. one worker process), each independent; a failed case is recorded and
//     the others go on;
//   - resume: a case whose complete folder exists in one of `resumeFrom` (an
//     earlier sweep's folder: OUT, OUT.interrupted, OUT.failed) is copied in
//     (atomically: copy, then rename) instead of run, if that sweep's manifest
//     has the same fingerprint (the study's inputs and settings: a case run
//     with another study file or duration is never taken for this one's);
//   - a progress callback after every case: done / failed / running / total
//     and an ETA from the mean wall time of the cases run so far.
// The stop token is polled before each case starts; cases running finish.
#include "kneesim/StudyRun.h"

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace kneesim {

struct SweepCase {
    std::string id;                           ///< [A-Za-z0-9_+=-] and '.', not starting with '.'
    std::vector<std::string> modelOverrides;  ///< e.g. "aACL.stiffness*=2"
    std::string configuration;                ///< the study's own (e.g. "elastic")
};

/// What an executor reports for one case.
struct SweepCaseOutcome {
    bool succeeded = false;
    bool interrupted = false;  ///< stopped by a signal: not complete, not a failure
    std::string error;         ///< why it failed
};

/// Runs one case into `caseFolder` (which must not exist unless complete).
using SweepCaseExecutor = std::function<SweepCaseOutcome(const SweepCase&, const std::filesystem::path& caseFolder)>;

struct SweepProgress {
    int total = 0, done = 0, resumed = 0, failed = 0, running = 0;
    double elapsed_s = 0, eta_s = 0;  ///< eta_s < 0: not known yet
    /// "12/78 done (3 resumed), 1 failed, 2 running, ETA 1 min 20 s"
    std::string line() const;
};

struct SweepOptions {
    int jobs = 1;
    std::vector<std::filesystem::path> resumeFrom;  ///< earlier sweep folders to take complete cases from
    /// What makes two sweeps' cases interchangeable (written to the manifest;
    /// resume only from a manifest with the same value).
    std::string fingerprint;
    /// Whether a case folder is complete; default: its run.json says
    /// "outcome": "succeeded" (what the program layer writes).
    std::function<bool(const std::filesystem::path&)> isComplete;
};

struct SweepCaseRecord {
    SweepCase sweepCase;
    std::string status = "not run";  ///< done, resumed, failed, interrupted, not run
    std::string error;
    double wall_s = 0;
};

struct SweepSummary {
    std::string fingerprint;
    std::vector<SweepCaseRecord> records;  ///< in case order
    int done = 0, resumed = 0, failed = 0, notRun = 0;
    double wall_s = 0;
    int jobs = 1;              ///< worker count it ran with
    bool interrupted = false;  ///< the stop token stopped it (or a case was interrupted)
    bool complete() const { return failed == 0 && notRun == 0 && !interrupted; }
    /// Earlier sweep folders not resumed from (no manifest, or another fingerprint), with why.
    std::vector<std::string> resumeSkipped;
};

/// Cases run (done or failed; not resumed) per minute of the sweep's wall
/// time; 0 when none ran.
double sweepCasesPerMinute(const SweepSummary& summary);

/// Throws std::invalid_argument naming `origin` for an empty, repeated or
/// unsafe id (it names a folder).
void validateSweepCases(const std::vector<SweepCase>& cases, const std::string& origin);

/// Default completeness test (SweepOptions::isComplete).
bool sweepCaseFolderComplete(const std::filesystem::path& caseFolder);

/// Run the sweep into `folder` (created if needed). `progress` may be empty.
SweepSummary runSweep(const std::vector<SweepCase>& cases, const std::filesystem::path& folder,
                      const SweepOptions& options, const SweepCaseExecutor& executor, StopToken stop = {},
                      const std::function<void(const SweepProgress&)>& progress = {});

/// The manifest (also written by runSweep): cases, statuses, errors, wall times.
void writeSweepManifest(const SweepSummary& summary, const std::filesystem::path& file);

}  // namespace kneesim
