#include "program/SweepProcesses.h"

#include "program/ChildProcess.h"

#include <csignal>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <unistd.h>

namespace kneesim::program {

std::string selfExecutable() {
    std::error_code ec;
    const std::filesystem::path p = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (ec) throw std::runtime_error("cannot find this program's executable (/proc/self/exe): " + ec.message());
    return p.string();
}

int defaultSweepJobs() {
    const unsigned n = std::thread::hardware_concurrency();
    return n > 0 ? int(n) : 1;
}

namespace {

std::string errorOf(const ChildResult& r) {
    std::istringstream in(r.stderrText);
    std::string line, lastError, last;
    while (std::getline(in, line)) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        const size_t cr = line.rfind('\r');  // progress lines rewrite themselves with \r
        if (cr != std::string::npos) line = line.substr(cr + 1);
        if (line.empty()) continue;
        last = line;
        // The worker's own "error: " prefix is dropped: the parent prints the
        // reason under its own (it read "error: error: <case>: ...").
        if (line.rfind("error:", 0) == 0) lastError = line.substr(line.rfind("error: ", 0) == 0 ? 7 : 6);
    }
    const std::string status =
        r.signal ? "killed by signal " + std::to_string(r.signal) : "exit status " + std::to_string(r.exitCode);
    if (!lastError.empty()) return lastError + " (" + status + ")";
    if (!last.empty()) return last + " (" + status + ")";
    return status;
}

}  // namespace

SweepCaseExecutor processExecutor(SweepCaseCommand command) {
    return [command](const SweepCase& c, const std::filesystem::path& folder) {
        SweepCaseOutcome o;
        const ChildResult r = runChildProcess(command(c, folder), /*discardStdout=*/true);
        if (!r.started) {
            o.error = r.error;
            return o;
        }
        o.succeeded = r.succeeded();
        o.interrupted = r.signal == SIGINT || r.signal == SIGTERM || r.exitCode == 130 || r.exitCode == 143;
        if (!o.succeeded && !o.interrupted) o.error = errorOf(r);
        return o;
    };
}

}  // namespace kneesim::program
