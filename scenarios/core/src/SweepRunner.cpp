#include "kneesim/SweepRunner.h"

#include "kneesim/StoTable.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <fstream>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <unistd.h>

namespace kneesim {

namespace fs = std::filesystem;

std::string SweepProgress::line() const {
    std::string s = std::to_string(done + resumed) + "/" + std::to_string(total) + " done";
    if (resumed) s += " (" + std::to_string(resumed) + " resumed)";
    s += ", " + std::to_string(failed) + " failed, " + std::to_string(running) + " running, ETA ";
    if (eta_s < 0) return s + "?";
    const long t = std::lround(eta_s);
    return s + (t >= 60 ? std::to_string(t / 60) + " min " : "") + std::to_string(t % 60) + " s";
}

void validateSweepCases(const std::vector<SweepCase>& cases, const std::string& origin) {
    std::set<std::string> seen;
    for (const SweepCase& c : cases) {
        if (c.id.empty() || c.id[0] == '.')
            throw std::invalid_argument(origin + ": sweep case id '" + c.id + "' is empty or starts with '.'");
        for (char ch : c.id)
            if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '+' || ch == '=' ||
                  ch == '.'))
                throw std::invalid_argument(origin + ": sweep case id '" + c.id +
                                            "' has a character other than letters, digits, _ - + = .");
        if (!seen.insert(c.id).second) throw std::invalid_argument(origin + ": sweep case id '" + c.id + "' repeats");
    }
}

bool sweepCaseFolderComplete(const fs::path& folder) {
    std::ifstream in(folder / "run.json");
    if (!in) return false;
    try {
        const nlohmann::json j = nlohmann::json::parse(in);
        return j.value("outcome", "") == "succeeded";
    } catch (const std::exception&) {
        return false;  // unreadable: not complete, the case runs again
    }
}

void writeSweepManifest(const SweepSummary& s, const fs::path& file) {
    nlohmann::json j;
    j["cases"] = nlohmann::json::array();
    for (const SweepCaseRecord& r : s.records) {
        nlohmann::json c = {{"id", r.sweepCase.id},
                            {"folder", "cases/" + r.sweepCase.id},
                            {"model_overrides", r.sweepCase.modelOverrides},
                            {"configuration", r.sweepCase.configuration},
                            {"status", r.status},
                            {"wall_s", r.wall_s}};
        if (!r.error.empty()) c["error"] = r.error;
        j["cases"].push_back(c);
    }
    j["fingerprint"] = s.fingerprint;
    j["total"] = s.records.size();
    j["done"] = s.done;
    j["resumed"] = s.resumed;
    j["failed"] = s.failed;
    j["not_run"] = s.notRun;
    j["interrupted"] = s.interrupted;
    j["wall_s"] = s.wall_s;
    j["jobs"] = s.jobs;
    j["cases_run_per_minute"] = sweepCasesPerMinute(s);
    writeTextFileAtomically(file.string(), j.dump(2) + "\n");
}

double sweepCasesPerMinute(const SweepSummary& s) {
    const int run = s.done + s.failed;
    return run > 0 && s.wall_s > 0 ? 60.0 * run / s.wall_s : 0.0;
}

namespace {

// Copy a complete case folder from an earlier sweep: copy to a private name,
// then rename, so the case folder is complete or absent.
bool adoptCase(const fs::path& from, const fs::path& to) {
    const fs::path tmp = to.string() + ".resume-" + std::to_string(::getpid());
    std::error_code ec;
    fs::remove_all(tmp, ec);
    fs::copy(from, tmp, fs::copy_options::recursive, ec);
    if (ec) {
        fs::remove_all(tmp, ec);
        return false;
    }
    fs::rename(tmp, to, ec);
    if (ec) fs::remove_all(tmp, ec);
    return !ec;
}

}  // namespace

SweepSummary runSweep(const std::vector<SweepCase>& cases, const fs::path& folder, const SweepOptions& options,
                      const SweepCaseExecutor& executor, StopToken stop,
                      const std::function<void(const SweepProgress&)>& progress) {
    validateSweepCases(cases, folder.string());
    const auto complete = options.isComplete ? options.isComplete : sweepCaseFolderComplete;
    const fs::path caseRoot = folder / "cases", manifest = folder / "manifest.json";
    fs::create_directories(caseRoot);
    const auto t0 = std::chrono::steady_clock::now();
    auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };

    SweepSummary s;
    s.fingerprint = options.fingerprint;
    s.jobs = std::max(1, options.jobs);
    std::vector<fs::path> resumeFrom;
    for (const fs::path& earlier : options.resumeFrom) {
        std::ifstream in(earlier / "manifest.json");
        if (!in) {
            if (fs::exists(earlier)) s.resumeSkipped.push_back(earlier.string() + ": no manifest.json");
            continue;
        }
        std::string theirs;
        try {
            theirs = nlohmann::json::parse(in).value("fingerprint", "");
        } catch (const std::exception&) {
            s.resumeSkipped.push_back(earlier.string() + ": unreadable manifest.json");
            continue;
        }
        if (theirs != options.fingerprint)
            s.resumeSkipped.push_back(earlier.string() + ": another study or settings (fingerprint differs)");
        else
            resumeFrom.push_back(earlier);
    }
    std::vector<size_t> toRun;
    for (const SweepCase& c : cases) {
        SweepCaseRecord r;
        r.sweepCase = c;
        const fs::path here = caseRoot / c.id;
        if (complete(here)) {
            r.status = "resumed";
        } else {
            std::error_code ec;
            fs::remove_all(here, ec);  // an incomplete folder of this sweep is never kept as a result
            for (const fs::path& earlier : resumeFrom)
                if (complete(earlier / "cases" / c.id) && adoptCase(earlier / "cases" / c.id, here)) {
                    r.status = "resumed";
                    break;
                }
        }
        if (r.status == "resumed")
            ++s.resumed;
        else
            toRun.push_back(s.records.size());
        s.records.push_back(r);
    }
    s.notRun = int(toRun.size());

    std::mutex m;
    int running = 0, ran = 0;
    double ranWall = 0;
    const int jobs = std::max(1, std::min(options.jobs, int(std::max<size_t>(1, toRun.size()))));
    auto report = [&] {  // under m
        s.wall_s = elapsed();
        writeSweepManifest(s, manifest);
        if (!progress) return;
        SweepProgress p;
        p.total = int(cases.size());
        p.done = s.done;
        p.resumed = s.resumed;
        p.failed = s.failed;
        p.running = running;
        p.elapsed_s = s.wall_s;
        const int left = s.notRun;
        p.eta_s = ran > 0 ? (ranWall / ran) * left / jobs : (left == 0 ? 0 : -1);
        progress(p);
    };
    {
        std::lock_guard<std::mutex> lock(m);
        report();
    }
    std::atomic<size_t> next{0};
    auto worker = [&] {
        for (;;) {
            if (stop.requested()) return;
            const size_t k = next.fetch_add(1);
            if (k >= toRun.size()) return;
            SweepCaseRecord& r = s.records[toRun[k]];
            {
                std::lock_guard<std::mutex> lock(m);
                ++running;
                report();
            }
            const auto c0 = std::chrono::steady_clock::now();
            SweepCaseOutcome o;
            try {
                o = executor(r.sweepCase, caseRoot / r.sweepCase.id);
            } catch (const std::exception& e) {
                o.error = e.what();
            }
            if (o.succeeded && !complete(caseRoot / r.sweepCase.id)) {
                o.succeeded = false;
                o.error = "the case reported success but its folder is not complete";
            }
            const double w = std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count();
            std::lock_guard<std::mutex> lock(m);
            --running;
            --s.notRun;
            r.wall_s = w;
            if (o.succeeded) {
                r.status = "done";
                ++s.done;
                ++ran;
                ranWall += w;
            } else if (o.interrupted) {
                r.status = "interrupted";
                s.interrupted = true;
                ++s.notRun;  // still to do
            } else {
                r.status = "failed";
                r.error = o.error.empty() ? "failed (no message)" : o.error;
                ++s.failed;
                ++ran;
                ranWall += w;
            }
            report();
        }
    };
    std::vector<std::thread> threads;
    for (int i = 0; i < jobs; ++i) threads.emplace_back(worker);
    for (std::thread& t : threads) t.join();
    std::lock_guard<std::mutex> lock(m);
    if (stop.requested() && s.notRun > 0) s.interrupted = true;
    report();
    return s;
}

}  // namespace kneesim
