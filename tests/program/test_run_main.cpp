// runMain / runParsed: one exit-code scheme (ExitCode.h), the stop flag, and
// the run status each results folder records about itself.
#include "program/ExitCode.h"
#include "program/NumericOption.h"
#include "program/ProgramRun.h"
#include "program/StopSignal.h"
#include "TestFolder.h"

#include "kneesim/InputError.h"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <csignal>
#include <sys/wait.h>
#include <unistd.h>

using namespace kneesim;
using namespace kneesim::program;
using namespace kneesim::test;
namespace fs = std::filesystem;

TEST(ExitCode, TheSchemeOfRELIABILITYmd) {
    EXPECT_EQ(exitCodeFor(RunOutcome::Succeeded), 0);
    EXPECT_EQ(exitCodeFor(RunOutcome::Failed), 1);
    EXPECT_EQ(exitCodeFor(RunOutcome::BadInput), 2);
    EXPECT_EQ(exitCodeFor(RunOutcome::Interrupted, SIGINT), 130);
    EXPECT_EQ(exitCodeFor(RunOutcome::Interrupted, SIGTERM), 143);
    EXPECT_EQ(exitCodeForParseResult(0), 0);  // --help
    for (int cli11 : {105, 106, 109, 114}) EXPECT_EQ(exitCodeForParseResult(cli11), 2) << cli11;
}

namespace {
int runWithArgs(std::vector<std::string> args, const std::string& out, const ProgramBody& body) {
    CLI::App app{"test program"};
    double x = 1;
    app.add_option("--x", x)->check(FiniteRange(0, 10));
    std::vector<char*> argv;
    static std::string name = "prog";
    argv.push_back(name.data());
    for (std::string& a : args) argv.push_back(a.data());
    return runMain("prog", app, int(argv.size()), argv.data(), out, OutputKind::Folder, body);
}
}  // namespace

TEST(RunMain, ParseErrorsAreExit2AndNothingIsCreated) {
    const fs::path base = freshFolder("parse");
    bool ran = false;
    const auto body = [&](ProgramRun&) { ran = true; };
    EXPECT_EQ(runWithArgs({"--x", "nan"}, (base / "out").string(), body), 2);  // CLI11: 105
    EXPECT_EQ(runWithArgs({"--unknown"}, (base / "out").string(), body), 2);   // CLI11: 109
    EXPECT_EQ(runWithArgs({"--x"}, (base / "out").string(), body), 2);         // CLI11: argument missing
    EXPECT_EQ(runWithArgs({"--help"}, (base / "out").string(), body), 0);
    EXPECT_FALSE(ran);
    EXPECT_TRUE(fs::is_empty(base));
}

TEST(RunMain, ExceptionsMapToTheScheme) {
    const fs::path base = freshFolder("exceptions");
    const std::string out = (base / "out").string();
    // Bad input found before writing anything: exit 2, no folder left at all.
    EXPECT_EQ(runParsed("prog", out, OutputKind::Folder,
                        [](ProgramRun&) { throw InputError("model.toml", "line 3", "expected a number"); }),
              2);
    EXPECT_EQ(runParsed("prog", out, OutputKind::Folder,
                        [](ProgramRun&) { throw std::invalid_argument("gain must be > 0"); }),
              2);
    EXPECT_TRUE(fs::is_empty(base));
    // A run that fails after writing: exit 1, its files in OUT.failed with the reason.
    EXPECT_EQ(runParsed("prog", out, OutputKind::Folder,
                        [](ProgramRun& run) {
                            writeFile(run.out() / "states.sto", "rows");
                            throw std::runtime_error("integrator gave up at t = 0.3 s");
                        }),
              1);
    const nlohmann::json st = nlohmann::json::parse(readFile(base / "out.failed" / "run.json"));
    EXPECT_EQ(st["outcome"], "failed");
    EXPECT_EQ(st["exit_code"], 1);
    EXPECT_EQ(st["failures"][0], "integrator gave up at t = 0.3 s");
    EXPECT_FALSE(fs::exists(base / "out"));
    // fail() without an exception (one case of a suite): exit 1 too.
    EXPECT_EQ(runParsed("prog", out, OutputKind::Folder, [](ProgramRun& run) { run.fail("5 of 22 runs failed"); }), 1);
    EXPECT_EQ(nlohmann::json::parse(readFile(base / "out.failed" / "run.json"))["failures"][0], "5 of 22 runs failed");
}

TEST(RunMain, InPlaceProgramsGetTheSameSchemeAndTheirFolderIsNotSwapped) {
    // kneesim-gait-report, kneesim-pressure-map, kneesim-view write into (or
    // only read) a folder they do not own: no working folder, no swap, no run.json.
    const fs::path dir = freshFolder("in_place");
    writeFile(dir / "states.sto", "the run's");
    EXPECT_EQ(runParsed("prog", dir.string(), OutputKind::InPlace,
                        [&](ProgramRun& run) {
                            EXPECT_EQ(run.out(), dir);
                            writeFile(run.out() / "summary.md", "report");
                        }),
              0);
    EXPECT_EQ(runParsed("prog", dir.string(), OutputKind::InPlace,
                        [](ProgramRun&) { throw InputError("summary.json", "model", "unknown model"); }),
              2);
    EXPECT_EQ(runParsed("prog", dir.string(), OutputKind::InPlace,
                        [](ProgramRun&) { throw std::runtime_error("the screen grab failed"); }),
              1);
    EXPECT_EQ(runParsed("prog", dir.string(), OutputKind::InPlace, [](ProgramRun& run) { run.fail("no map"); }), 1);
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir.parent_path()))
        if (e.path().filename().string().rfind(dir.filename().string(), 0) == 0)
            names.push_back(e.path().filename().string());
    EXPECT_EQ(names, std::vector<std::string>{dir.filename().string()}) << "no .partial, .failed or .previous";
    EXPECT_FALSE(fs::exists(dir / "run.json"));
    EXPECT_EQ(readFile(dir / "states.sto"), "the run's");
}

TEST(RunMain, AWarningKeepsExit0AndIsRecordedInTheSummaries) {
    const fs::path base = freshFolder("warning");
    const int code = runParsed("prog", (base / "out").string(), OutputKind::Folder, [](ProgramRun& run) {
        writeFile(run.out() / "summary.json", "{\"windows\": 3}");
        writeFile(run.out() / "summary.md", "# Title\n\nbody\n");
        run.warn("plotting failed (plot_cmc.py)");
    });
    EXPECT_EQ(code, 0);
    const nlohmann::json s = nlohmann::json::parse(readFile(base / "out" / "summary.json"));
    EXPECT_EQ(s["windows"], 3);  // the program's own keys kept
    EXPECT_EQ(s["run_status"]["outcome"], "succeeded");
    EXPECT_EQ(s["run_status"]["warnings"][0], "plotting failed (plot_cmc.py)");
    const std::string md = readFile(base / "out" / "summary.md");
    EXPECT_EQ(md.rfind("# Title\n", 0), 0u) << md;  // the title stays first
    EXPECT_NE(md.find("**Run status: succeeded**"), std::string::npos) << md;
    EXPECT_NE(md.find("- warning: plotting failed"), std::string::npos) << md;
}

namespace {
/// Default SIGINT/SIGTERM in this test process while alive: a test binary
/// started as a background job inherits them ignored, and runMain keeps an
/// ignored signal ignored (StopSignal.h).
struct DefaultStopSignals {
    struct sigaction savedInt {
    }, savedTerm{};
    DefaultStopSignals() {
        struct sigaction dfl {};
        dfl.sa_handler = SIG_DFL;
        sigemptyset(&dfl.sa_mask);
        sigaction(SIGINT, &dfl, &savedInt);
        sigaction(SIGTERM, &dfl, &savedTerm);
    }
    ~DefaultStopSignals() {
        sigaction(SIGINT, &savedInt, nullptr);
        sigaction(SIGTERM, &savedTerm, nullptr);
    }
};
}  // namespace

TEST(RunMain, ASignalStopsAtTheNextSafePointAndExits130Or143) {
    const DefaultStopSignals defaults;
    for (int sig : {SIGINT, SIGTERM}) {
        const fs::path base = freshFolder("signal" + std::to_string(sig));
        writeFile(base / "out" / "summary.md", "# previous\n");
        int stepsDone = 0;
        const int code = runParsed("prog", (base / "out").string(), OutputKind::Folder, [&](ProgramRun& run) {
            for (int step = 0; step < 10 && !run.stopRequested(); ++step) {
                ++stepsDone;
                if (step == 2) std::raise(sig);  // handled: the process goes on
            }
            writeFile(run.out() / "summary.md", "# this run\n" + std::to_string(stepsDone) + " steps\n");
        });
        EXPECT_EQ(code, 128 + sig);
        EXPECT_EQ(stepsDone, 3);
        EXPECT_EQ(readFile(base / "out" / "summary.md"), "# previous\n");
        const std::string md = readFile(base / "out.interrupted" / "summary.md");
        EXPECT_NE(md.find(sig == SIGINT ? "interrupted by SIGINT" : "interrupted by SIGTERM"), std::string::npos) << md;
        EXPECT_NE(md.find("3 steps"), std::string::npos);
        EXPECT_EQ(stopSignal(), 0);  // cleared when runParsed returns
    }
    // The handlers are back to what they were before runParsed.
    struct sigaction now;
    sigaction(SIGINT, nullptr, &now);
    EXPECT_EQ(now.sa_handler, SIG_DFL);
    sigaction(SIGTERM, nullptr, &now);
    EXPECT_EQ(now.sa_handler, SIG_DFL);
}

TEST(RunMain, StopIfRequestedThrowsFromInsideALibraryLoop) {
    const DefaultStopSignals defaults;
    const fs::path base = freshFolder("stopif");
    int windows = 0;
    const int code = runParsed("prog", (base / "out").string(), OutputKind::Folder, [&](ProgramRun& run) {
        try {
            for (int w = 0; w < 100; ++w) {  // stands for MuscleCmc::run calling its observer
                ++windows;
                if (w == 4) std::raise(SIGINT);
                run.stopIfRequested();
            }
        } catch (const Interrupted& e) {
            EXPECT_EQ(e.signal(), SIGINT);
        }
        writeFile(run.out() / "tracking.sto", std::to_string(windows));
    });
    EXPECT_EQ(code, 130);
    EXPECT_EQ(windows, 5);
    EXPECT_EQ(readFile(base / "out.interrupted" / "tracking.sto"), "5");
    EXPECT_EQ(nlohmann::json::parse(readFile(base / "out.interrupted" / "run.json"))["signal"], "SIGINT");
}

TEST(RunMain, AnUnwritableOutputIsExit2BeforeTheBodyRuns) {
    const fs::path base = freshFolder("unwritable");
    writeFile(base / "a_file", "x");
    bool ran = false;
    EXPECT_EQ(
        runParsed("prog", (base / "a_file" / "out").string(), OutputKind::Folder, [&](ProgramRun&) { ran = true; }), 2);
    EXPECT_FALSE(ran);
}

// A killed run's OUT.partial-<pid> (a dead pid): moved to OUT.abandoned-<pid>,
// the run goes ahead (exit 0) and its run.json carries the warning. One of a
// live process: exit 2 before the body runs, naming the pid.
TEST(RunMain, LeftoversOfKilledRunsAreAbandonedAndALiveRunIsRefused) {
    const fs::path base = freshFolder("leftovers");
    const std::string out = (base / "out").string();
    const pid_t child = ::fork();
    if (child == 0) ::_exit(0);
    ::waitpid(child, nullptr, 0);  // child's pid is now dead
    const std::string dead = std::to_string(child);
    writeFile(base / ("out.partial-" + dead) / "x", "stale");
    bool ran = false;
    EXPECT_EQ(runParsed("prog", out, OutputKind::Folder,
                        [&](ProgramRun& r) {
                            ran = true;
                            writeFile(r.out() / "result.txt", "ok");
                        }),
              0);
    EXPECT_TRUE(ran);
    EXPECT_EQ(readFile(base / ("out.abandoned-" + dead) / "x"), "stale");
    const nlohmann::json st = nlohmann::json::parse(readFile(base / "out" / "run.json"));
    ASSERT_EQ(st["warnings"].size(), 1u);
    EXPECT_NE(st["warnings"][0].get<std::string>().find("out.abandoned-" + dead), std::string::npos);

    const std::string live = std::to_string(::getppid());
    writeFile(base / ("out.partial-" + live) / "x", "being written");
    ran = false;
    EXPECT_EQ(runParsed("prog", out, OutputKind::Folder, [&](ProgramRun&) { ran = true; }), 2);
    EXPECT_FALSE(ran);
    EXPECT_EQ(readFile(base / ("out.partial-" + live) / "x"), "being written");
    EXPECT_EQ(readFile(base / "out" / "result.txt"), "ok");
}

TEST(RunMain, ASignalIgnoredAtStartStaysIgnored) {
    struct sigaction ign {
    }, saved{};
    ign.sa_handler = SIG_IGN;
    sigemptyset(&ign.sa_mask);
    sigaction(SIGINT, &ign, &saved);
    const fs::path base = freshFolder("ignored");
    const int code = runParsed("prog", (base / "out").string(), OutputKind::Folder, [](ProgramRun& run) {
        std::raise(SIGINT);  // ignored: no stop
        EXPECT_FALSE(run.stopRequested());
        writeFile(run.out() / "summary.md", "# done\n");
    });
    struct sigaction now;
    sigaction(SIGINT, nullptr, &now);
    sigaction(SIGINT, &saved, nullptr);
    EXPECT_EQ(code, 0);
    EXPECT_EQ(now.sa_handler, SIG_IGN);
}
