// ChildProcess (scenarios/programs/program): a child started from an argument vector gets
// every argument verbatim (no shell: spaces, quotes and $(...) are just
// characters), and a failing child's stderr and exit code come back.
#include "program/ChildProcess.h"
#include "program/PlotScripts.h"
#include "program/SweepProcesses.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

using kneesim::program::runChildProcess;

namespace {
const char* const kPython = "/usr/bin/python3";
}

TEST(ChildProcess, ArgumentsReachTheChildVerbatimAndItsStderrComesBack) {
    const std::string tmp = std::string(KNEESIM_TEST_TMP_DIR) + "/child_process";
    std::filesystem::create_directories(tmp);
    const std::string pwned = tmp + "/PWNED";
    std::filesystem::remove(pwned);
    const std::vector<std::string> args = {"two words", "a \"quoted\" 'one'", "$(touch " + pwned + ")", "`id`; exit 0",
                                           ""};
    // The child writes its arguments, one per line between markers, to stderr
    // and fails with exit code 3.
    std::vector<std::string> argv = {kPython, "-c",
                                     "import sys\n"
                                     "for a in sys.argv[1:]: sys.stderr.write('<' + a + '>\\n')\n"
                                     "sys.exit(3)"};
    argv.insert(argv.end(), args.begin(), args.end());
    const auto r = runChildProcess(argv, /*discardStdout=*/true);
    ASSERT_TRUE(r.started) << r.error;
    EXPECT_EQ(r.exitCode, 3);
    EXPECT_EQ(r.signal, 0);
    EXPECT_FALSE(r.succeeded());
    std::string expected;
    for (const auto& a : args) expected += "<" + a + ">\n";
    EXPECT_EQ(r.stderrText, expected);
    EXPECT_FALSE(std::filesystem::exists(pwned)) << "a shell ran the $(...) argument";
}

TEST(ChildProcess, ASucceedingChildAndAMissingProgram) {
    const auto ok = runChildProcess({kPython, "-c", "pass"});
    EXPECT_TRUE(ok.succeeded()) << ok.error << ok.stderrText;
    EXPECT_TRUE(ok.stderrText.empty());

    const auto missing = runChildProcess({"/nonexistent/program", "x"});
    EXPECT_FALSE(missing.started);
    EXPECT_FALSE(missing.succeeded());
    EXPECT_NE(missing.error.find("/nonexistent/program"), std::string::npos) << missing.error;

    const auto killed = runChildProcess({kPython, "-c", "import os, signal; os.kill(os.getpid(), signal.SIGTERM)"});
    ASSERT_TRUE(killed.started);
    EXPECT_EQ(killed.signal, 15);
    EXPECT_FALSE(killed.succeeded());
}

TEST(PlotScripts, AMissingMatplotlibIsAWarningNotAFailure) {
    // A plot script that fails as plot_*.py do where matplotlib is missing.
    const std::string dir = std::string(KNEESIM_TEST_TMP_DIR) + "/fake_tools";
    std::filesystem::create_directories(dir);
    std::ofstream(dir + "/plot_fake.py") << "raise ModuleNotFoundError(\"No module named 'matplotlib'\")\n";
    setenv("KNEESIM_TOOLS_DIR", dir.c_str(), 1);
    testing::internal::CaptureStderr();
    const bool plotted = kneesim::program::runPlotScript("plot_fake.py", dir, /*quiet=*/true);
    const std::string err = testing::internal::GetCapturedStderr();
    unsetenv("KNEESIM_TOOLS_DIR");
    EXPECT_FALSE(plotted);
    EXPECT_NE(err.find("warning: plotting with plot_fake.py failed"), std::string::npos) << err;
    EXPECT_NE(err.find("matplotlib is not installed"), std::string::npos) << err;
    EXPECT_NE(err.find("ModuleNotFoundError"), std::string::npos) << err;  // the child's own stderr
}

// A failed worker's error is its last "error:" line without that prefix (the
// parent prints it under its own), then its exit status.
TEST(SweepProcesses, AFailedWorkersErrorIsItsLastErrorLineWithoutThePrefix) {
    const auto execute = kneesim::program::processExecutor([](const kneesim::SweepCase&, const std::filesystem::path&) {
        return std::vector<std::string>{kPython, "-c",
                                        "import sys\n"
                                        "sys.stderr.write('progress 10 %\\rprogress 50 %\\n')\n"
                                        "sys.stderr.write('error: case1: CMC failed at t = 1 s\\n')\n"
                                        "sys.stderr.write('a last line\\n')\n"
                                        "sys.exit(1)"};
    });
    const kneesim::SweepCaseOutcome o = execute({"case1", {}, ""}, std::filesystem::path(KNEESIM_TEST_TMP_DIR));
    EXPECT_FALSE(o.succeeded);
    EXPECT_FALSE(o.interrupted);
    EXPECT_EQ(o.error, "case1: CMC failed at t = 1 s (exit status 1)");
}
