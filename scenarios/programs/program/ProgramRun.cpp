#include "program/ProgramRun.h"

#include "program/RunStatusFiles.h"
#include "program/StopSignal.h"

#include "kneesim/InputError.h"

#include <cstdio>
#include <optional>
#include <stdexcept>

namespace kneesim::program {

bool ProgramRun::stopRequested() const {
    return stopSignal() != 0;
}

void ProgramRun::stopIfRequested() const {
    if (const int s = stopSignal()) throw Interrupted(s);
}

void ProgramRun::warn(const std::string& message) {
    std::fprintf(stderr, "\nwarning: %s\n", message.c_str());
    warnings_.push_back(message);
}

void ProgramRun::fail(const std::string& reason) {
    failures_.push_back(reason);
}

int runMain(const std::string& program, CLI::App& app, int argc, char** argv, const std::string& out, OutputKind kind,
            const ProgramBody& body) {
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        // app.exit prints the help text (code 0) or the error and the usage hint.
        return exitCodeForParseResult(app.exit(e));
    }
    return runParsed(program, out, kind, body);
}

namespace {

// The body under the stop flag, its exceptions mapped to the outcome.
RunStatus runBody(const std::string& program, ProgramRun& run, const ProgramBody& body) {
    RunStatus status;
    status.program = program;
    {
        const StopSignalGuard stopOnSignal;
        try {
            body(run);
        } catch (const Interrupted&) {
            // A safe point saw the stop flag; the outcome follows from it below.
        } catch (const InputError& e) {
            status.outcome = RunOutcome::BadInput;
            run.fail(e.what());
        } catch (const std::invalid_argument& e) {  // a library's precondition on a user value
            status.outcome = RunOutcome::BadInput;
            run.fail(e.what());
        } catch (const std::exception& e) {
            status.outcome = RunOutcome::Failed;
            run.fail(e.what());
        } catch (...) {
            status.outcome = RunOutcome::Failed;
            run.fail("an unknown exception");
        }
        status.signal = stopSignal();
    }
    if (status.outcome == RunOutcome::Succeeded && status.signal != 0) status.outcome = RunOutcome::Interrupted;
    if (status.outcome == RunOutcome::Succeeded && run.failed()) status.outcome = RunOutcome::Failed;
    status.exitCode = exitCodeFor(status.outcome, status.signal);
    status.failures = run.failures();
    status.warnings = run.warnings();
    for (const std::string& f : status.failures) std::fprintf(stderr, "\nerror: %s\n", f.c_str());
    return status;
}

}  // namespace

int runParsed(const std::string& program, const std::string& out, OutputKind kind, const ProgramBody& body) {
    if (kind == OutputKind::InPlace) {  // nothing to prepare or swap: the same scheme of outcomes and exit codes
        ProgramRun run(out);
        const RunStatus status = runBody(program, run, body);
        if (status.outcome == RunOutcome::Interrupted)
            std::fprintf(stderr, "%s: %s\n", program.c_str(), describe(status).c_str());
        return status.exitCode;
    }
    std::optional<RunFolder> folder;
    try {
        folder.emplace(out, kind);
    } catch (const InputError& e) {
        std::fprintf(stderr, "error: %s: %s\n", program.c_str(), e.what());
        return exitCodeFor(RunOutcome::BadInput);
    }

    ProgramRun run(folder->workingPath());
    for (const std::string& w : folder->warnings()) run.warn(w);
    const RunStatus status = runBody(program, run, body);

    if (status.outcome == RunOutcome::BadInput && folder->isEmpty()) {
        folder->discard();  // nothing was computed: nothing to keep, --out untouched
        return status.exitCode;
    }
    try {
        if (kind == OutputKind::Folder) writeRunStatus(folder->workingPath(), status);
        const std::filesystem::path where = folder->finish(status.outcome);
        if (status.outcome == RunOutcome::Succeeded) {
            std::fprintf(stderr, "%s: results in %s\n", program.c_str(), where.string().c_str());
        } else {
            std::error_code ec;
            const bool earlier = std::filesystem::exists(folder->destination(), ec);
            std::fprintf(stderr, "%s: %s; what was computed is in %s (%s%s)\n", program.c_str(),
                         describe(status).c_str(), where.string().c_str(), folder->destination().string().c_str(),
                         earlier ? " untouched" : " not written");
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "error: %s: writing the results: %s (this run's files: %s)\n", program.c_str(), e.what(),
                     folder->workingPath().string().c_str());
        return exitCodeFor(RunOutcome::Failed);
    }
    return status.exitCode;
}

}  // namespace kneesim::program
