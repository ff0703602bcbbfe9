#pragma once
// runMain: the one entry point of every kneesim program (a facade over
// ExitCode, NumericOption, StopSignal, RunFolder and RunStatusFiles). A main
// declares its options on a CLI::App, then hands the rest to runMain:
//
//     return kneesim::program::runMain(app, argc, argv, outDir, OutputKind::Folder,
//                                      [&](ProgramRun& run) { ...; write into run.out(); });
//
// runMain parses the command line (parse errors -> exit 2), checks the output
// path before any work, installs the SIGINT/SIGTERM stop flag, runs the body,
// maps what it threw to the exit-code scheme of ExitCode.h (InputError and
// std::invalid_argument -> 2, Interrupted -> 130/143, any other exception -> 1),
// records the outcome and the warnings in the run's summary files, and swaps
// the results into place (RunFolder.h).
#include "program/ExitCode.h"
#include "program/RunFolder.h"
#include "program/StopSignal.h"
#include "kneesim/StudyRun.h"

#include <CLI/CLI.hpp>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace kneesim::program {

/// What a running program may ask of the program layer.
class ProgramRun {
public:
    explicit ProgramRun(std::filesystem::path out) : out_(std::move(out)) {}

    /// Where this run writes: its fresh working folder (or, for a program that
    /// writes one file, the working file's path). Never the final --out.
    const std::filesystem::path& out() const { return out_; }
    /// out() / name, as a string for the writers.
    std::string file(const std::string& name) const { return (out_ / name).string(); }

    /// True once SIGINT or SIGTERM arrived: finish the current step, write
    /// what exists, return.
    bool stopRequested() const;
    /// Throws Interrupted if a stop was requested (for observers called from
    /// inside a library loop, e.g. MuscleCmc::run).
    void stopIfRequested() const;
    /// The stop request as the studies take it (kneesim::StopToken).
    StopToken stopToken() const { return StopToken(stopRequestedFlag()); }

    /// A problem that does not invalidate the results (a plot that failed, an
    /// implausible input): printed now, kept in the summary.
    void warn(const std::string& message);
    const std::vector<std::string>& warnings() const { return warnings_; }

    /// The run (or one case of a suite) failed: exit 1, results to OUT.failed.
    /// The body still writes what it computed. Repeated calls keep every reason.
    void fail(const std::string& reason);
    bool failed() const { return !failures_.empty(); }
    const std::vector<std::string>& failures() const { return failures_; }

private:
    std::filesystem::path out_;
    std::vector<std::string> warnings_, failures_;
};

using ProgramBody = std::function<void(ProgramRun&)>;

/// See the file comment. `out` is read after parsing (it is usually the
/// variable an --out option writes into); `program` names the program in
/// messages and in run.json.
int runMain(const std::string& program, CLI::App& app, int argc, char** argv, const std::string& out, OutputKind kind,
            const ProgramBody& body);

/// The part of runMain after parsing (for tests and for callers that parse
/// themselves).
int runParsed(const std::string& program, const std::string& out, OutputKind kind, const ProgramBody& body);

}  // namespace kneesim::program
