#include "program/RunStatusFiles.h"

#include "kneesim/StoTable.h"

#include <nlohmann/json.hpp>

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace kneesim::program {

namespace fs = std::filesystem;

namespace {
const char* outcomeName(RunOutcome o) {
    switch (o) {
        case RunOutcome::Succeeded:
            return "succeeded";
        case RunOutcome::Failed:
            return "failed";
        case RunOutcome::BadInput:
            return "bad input";
        case RunOutcome::Interrupted:
            return "interrupted";
    }
    return "failed";
}

const char* signalName(int s) {
    return s == SIGINT ? "SIGINT" : s == SIGTERM ? "SIGTERM" : "a signal";
}

nlohmann::json statusJson(const RunStatus& s) {
    nlohmann::json j;
    j["program"] = s.program;
    j["outcome"] = outcomeName(s.outcome);
    j["interrupted"] = s.outcome == RunOutcome::Interrupted;
    if (s.outcome == RunOutcome::Interrupted) j["signal"] = signalName(s.signal);
    j["exit_code"] = s.exitCode;
    j["failures"] = s.failures;
    j["warnings"] = s.warnings;
    return j;
}

std::string readWhole(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    if (!in) throw std::runtime_error("cannot read '" + p.string() + "'");
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}
}  // namespace

std::string describe(const RunStatus& s) {
    if (s.outcome == RunOutcome::Interrupted) return std::string("interrupted by ") + signalName(s.signal);
    return outcomeName(s.outcome);
}

void writeRunStatus(const fs::path& folder, const RunStatus& status) {
    const nlohmann::json st = statusJson(status);
    writeTextFileAtomically((folder / "run.json").string(), st.dump(2) + "\n");

    const fs::path js = folder / "summary.json";
    if (fs::exists(js)) {
        nlohmann::json summary = nlohmann::json::parse(readWhole(js), nullptr, /*allow_exceptions=*/false);
        if (summary.is_object()) {
            summary["run_status"] = st;
            writeTextFileAtomically(js.string(), summary.dump(2) + "\n");
        }
    }
    const fs::path md = folder / "summary.md";
    if (fs::exists(md)) {
        std::string text = readWhole(md);
        std::ostringstream line;
        line << "**Run status: " << describe(status) << "** (exit code " << status.exitCode << ")";
        if (status.outcome == RunOutcome::Interrupted)
            line << ": the tables hold only what was computed before the signal";
        line << ".\n";
        if (!status.failures.empty() || !status.warnings.empty()) line << "\n";
        for (const std::string& f : status.failures) line << "- failure: " << f << "\n";
        for (const std::string& w : status.warnings) line << "- warning: " << w << "\n";
        line << "\n";
        // After the title line and its blank line, so the heading stays first
        // and one blank line separates each paragraph.
        size_t at = text.find('\n');
        at = at == std::string::npos ? text.size() : at + 1;
        if (at < text.size() && text[at] == '\n')
            ++at;
        else
            line.str("\n" + line.str());
        text.insert(at, line.str());
        writeTextFileAtomically(md.string(), text);
    }
}

}  // namespace kneesim::program
