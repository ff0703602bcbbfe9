#pragma once
// ExitCode: the one exit-code scheme of every kneesim program (RELIABILITY.md).
//   0    everything asked for was computed and written
//   1    a run failed (or one case of a suite, or a row without equilibrium);
//        what was computed is written to OUT.failed
//   2    bad input: a command-line option (including CLI11's parse errors,
//        which CLI11 itself would report as 105, 109, 114, ...), a model or data
//        file, or an unusable output path; nothing was computed
//   130  interrupted by SIGINT (128 + 2), 143 by SIGTERM (128 + 15); what was
//        computed is written to OUT.interrupted
// The shell's convention 128 + signal number is kept so that scripts see the
// same code as for a process the signal had killed.
#include <csignal>

namespace kneesim::program {

enum class RunOutcome { Succeeded, Failed, BadInput, Interrupted };

namespace exit_code {
constexpr int kSucceeded = 0;
constexpr int kRunFailed = 1;
constexpr int kBadInput = 2;
constexpr int kSignalBase = 128;
}  // namespace exit_code

/// The exit code for an outcome; `signal` is the signal number of an
/// interruption (SIGINT, SIGTERM) and is ignored otherwise.
int exitCodeFor(RunOutcome outcome, int signal = 0);

/// The exit code for a CLI11 parse result: `cli11ExitCode` is what
/// CLI::App::exit returned (0 for --help, CLI11's own codes otherwise).
int exitCodeForParseResult(int cli11ExitCode);

/// For a program that writes no results folder of its own (runMain does this
/// for the others): called inside a catch (...) block, prints
/// "<program>: <what>" to stderr and returns the exit code of the exception
/// being handled: bad input (InputError, std::invalid_argument) or a failed run.
int reportCurrentException(const char* program);

}  // namespace kneesim::program
