#include "program/ExitCode.h"

#include "kneesim/InputError.h"

#include <cstdio>
#include <exception>
#include <stdexcept>

namespace kneesim::program {

int exitCodeFor(RunOutcome outcome, int signal) {
    switch (outcome) {
        case RunOutcome::Succeeded:
            return exit_code::kSucceeded;
        case RunOutcome::Failed:
            return exit_code::kRunFailed;
        case RunOutcome::BadInput:
            return exit_code::kBadInput;
        case RunOutcome::Interrupted:
            // An interruption without a signal (a stop asked for in-process) is
            // reported as SIGINT, the user's stop.
            return exit_code::kSignalBase + (signal > 0 ? signal : SIGINT);
    }
    return exit_code::kRunFailed;
}

int exitCodeForParseResult(int cli11ExitCode) {
    return cli11ExitCode == 0 ? exit_code::kSucceeded : exit_code::kBadInput;
}

int reportCurrentException(const char* program) {
    try {
        throw;
    } catch (const InputError& e) {
        std::fprintf(stderr, "%s: %s\n", program, e.what());
        return exit_code::kBadInput;
    } catch (const std::invalid_argument& e) {
        std::fprintf(stderr, "%s: %s\n", program, e.what());
        return exit_code::kBadInput;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: %s\n", program, e.what());
        return exit_code::kRunFailed;
    } catch (...) {
        std::fprintf(stderr, "%s: an unknown exception\n", program);
        return exit_code::kRunFailed;
    }
}

}  // namespace kneesim::program
