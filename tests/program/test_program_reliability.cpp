// End to end, the built programs as child processes (argument vectors, no
// shell): every row of RELIABILITY.md's table of bad inputs gets the exit code
// and the message the table promises, and SIGINT during a CMC run keeps the
// windows computed.
#include "GaitFixtures.h"
#include "SpawnedProgram.h"
#include "TestFolder.h"

#include "kneesim/StoTable.h"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cmath>
#include <csignal>
#include <sstream>
#include <thread>

using namespace kneesim;
using namespace kneesim::test;
namespace fs = std::filesystem;

namespace {

struct Case {
    int line;
    std::string program, arguments, message;
    int exitCode;
};

std::string trim(std::string s) {
    const auto notSpace = [](unsigned char c) { return !std::isspace(c); };
    s.erase(s.begin(), std::find_if(s.begin(), s.end(), notSpace));
    s.erase(std::find_if(s.rbegin(), s.rend(), notSpace).base(), s.end());
    if (s.size() >= 2 && s.front() == '`' && s.back() == '`') s = s.substr(1, s.size() - 2);
    return s;
}

/// The table rows of RELIABILITY.md: "| program | `arguments` | exit | `message fragment` |".
std::vector<Case> readCases() {
    std::istringstream in(readFile(fs::path(KNEESIM_SOURCE_DIR) / "RELIABILITY.md"));
    std::vector<Case> cases;
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
        ++n;
        if (line.rfind("| kneesim-", 0) != 0) continue;
        std::vector<std::string> cells;
        std::stringstream ss(line.substr(1));
        std::string cell;
        while (std::getline(ss, cell, '|')) cells.push_back(trim(cell));
        if (cells.size() < 4)
            ADD_FAILURE() << "RELIABILITY.md line " << n << ": expected 4 cells: " << line;
        else
            cases.push_back({n, cells[0], cells[1], cells[3], std::stoi(cells[2])});
    }
    return cases;
}

std::string replaceAll(std::string s, const std::string& from, const std::string& to) {
    for (size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size()))
        s.replace(p, from.size(), to);
    return s;
}

/// The data files the table's rows name as {fixtures}/...
fs::path writeFixtures() {
    const fs::path f = freshFolder("reliability_fixtures");
    writeFile(f / "a_file", "a regular file where a folder is needed\n");
    // Knee flexion 5..60 deg over 0..1 s without an inDegrees line (version 1: read as radians).
    for (const auto& [name, header] : std::vector<std::pair<std::string, std::string>>{
             {"flexion_deg_no_header.mot", "version=1\n"}, {"flexion_deg_legacy.mot", "nRows=101\n"}}) {
        std::ostringstream o;
        o << "flexion\n" << header << "endheader\ntime\tknee_flexion\n";
        for (int i = 0; i <= 100; ++i) o << i * 0.01 << '\t' << 5 + 55 * std::sin(M_PI / 2 * i * 0.01) << '\n';
        writeFile(f / name, o.str());
    }
    // Hip flexion 20 + 110 t deg over 0..1 s (inDegrees=yes): past gait2392's
    // 120 deg from t = 10/11 s, so first on the millisecond grid at 0.910 s.
    {
        std::ostringstream o;
        o << "hip ramp\nversion=1\ninDegrees=yes\nendheader\ntime\thip_flexion\n";
        for (int i = 0; i <= 100; ++i) o << i * 0.01 << '\t' << 20 + 110 * i * 0.01 << '\n';
        writeFile(f / "hip_flexion_ramp_130deg.mot", o.str());
    }
    // The built-in knee whose cartilage mesh is read as if it were in mm
    // (scaled by 1000 instead of 1): 1000 times the size of the plateaus.
    {
        const fs::path knee = fs::path(KNEESIM_SOURCE_DIR) / "models" / "knee";
        std::string text = readFile(knee / "knee.toml");
        text = replaceAll(text, "mesh_file = \"femur_cartilage.stl\"",
                          "mesh_file = \"" + (knee / "femur_cartilage.stl").string() + "\"\nmesh_scale_to_m = 1000.0");
        text = replaceAll(text, "path_file = \"patellar_path.csv\"",
                          "path_file = \"" + (knee / "patellar_path.csv").string() + "\"");
        writeFile(f / "knee_mesh_scaled_1000.toml", text);
    }
    // The built-in knee without its ligament bundles (the laxity rig removes the
    // ITB): an AP load test has nothing to hold it. The patellar tendon goes too:
    // alone (48 mm long, Table 4) it holds the tibia, 44 mm anterior and 120 mm
    // posterior at 30 deg, an equilibrium but no test of a failed run.
    writeFile(f / "no_ligaments.toml",
              "base = \"" + (fs::path(KNEESIM_SOURCE_DIR) / "models" / "knee" / "knee.toml").string() +
                  "\"\nremove_ligaments = [\"aACL\", \"pACL\", \"aPCL\", \"pPCL\", \"aMCL\", \"iMCL\", \"pMCL\", "
                  "\"aCM\", \"pCM\", \"LCL\", \"PFL\", \"CAPa\", \"CAPl\", \"CAPo\", \"CAPm\", \"patlig\", "
                  "\"Med_patlig\", \"Lat_patlig\"]\n");
    writeGaitFixtures(f, fs::path(KNEESIM_MODEL_DIR));  // kneesim-gait's bad trials (GaitFixtures.h)
    // Results folders for kneesim-pressure-map: states.sto over 0..1 s with only
    // the knee flexion column, summary.json naming the built-in knee (or a model
    // that does not exist); and a folder without states.sto.
    {
        const std::string states =
            "states\nversion=1\ninDegrees=no\nendheader\ntime\tknee_flexion\n0\t0\n0.5\t0.3\n1\t0.6\n";
        const std::string knee = (fs::path(KNEESIM_MODEL_DIR) / "knee" / "knee.toml").string();
        fs::create_directories(f / "results_flexion_only");
        writeFile(f / "results_flexion_only" / "states.sto", states);
        writeFile(f / "results_flexion_only" / "summary.json", "{\"model\": \"" + knee + "\"}\n");
        fs::create_directories(f / "results_unknown_model");
        writeFile(f / "results_unknown_model" / "states.sto", states);
        writeFile(f / "results_unknown_model" / "summary.json", "{\"model\": \"/nonexistent/knee.toml\"}\n");
        fs::create_directories(f / "results_no_states");
        writeFile(f / "results_no_states" / "summary.json", "{\"model\": \"" + knee + "\"}\n");
    }
    // Loading studies (models/studies/loading.toml with absolute paths) whose
    // loads file or sweep is broken in one place.
    {
        const fs::path studies = fs::path(KNEESIM_SOURCE_DIR) / "models" / "studies";
        const std::string study =
            replaceAll(readFile(studies / "loading.toml"), "flexion_study = \"knee_flexion.toml\"",
                       "flexion_study = \"" + (studies / "knee_flexion.toml").string() + "\"");
        const std::string loads = readFile(studies / "chapter4_loads.toml");
        const auto variant = [&](const std::string& name, const std::string& studyText, const std::string& loadsText) {
            writeFile(f / (name + "_loads.toml"), loadsText);
            writeFile(f / (name + ".toml"),
                      replaceAll(studyText, "loads = \"chapter4_loads.toml\"", "loads = \"" + name + "_loads.toml\""));
        };
        // The elastic load without its loaded body.
        std::string noBody = loads;
        noBody.replace(noBody.find("loaded_body = \"tibia\"\n"), std::string("loaded_body = \"tibia\"\n").size(), "");
        variant("loading_no_body", study, noBody);
        variant("loading_nan_coefficient", study,
                replaceAll(loads, "stiffness_N_per_deg = -4.0", "stiffness_N_per_deg = nan"));
        variant("loading_unknown_bundle", replaceAll(study, "bundles = [\"aACL\",", "bundles = [\"aACL\", \"ACLL\","),
                loads);
    }
    return f;
}

}  // namespace

TEST(ProgramReliability, EveryCaseOfRELIABILITYmdGetsItsExitCodeAndMessage) {
    const std::vector<Case> cases = readCases();
    ASSERT_GE(cases.size(), 20u) << "the table in RELIABILITY.md was not found";
    const fs::path fixtures = writeFixtures();
    for (const Case& c : cases) {
        const fs::path tmp = freshFolder("reliability_case_" + std::to_string(c.line));
        std::vector<std::string> args;
        std::istringstream words(c.arguments);
        for (std::string w; words >> w;)
            args.push_back(replaceAll(replaceAll(w, "{fixtures}", fixtures.string()), "{tmp}", tmp.string()));
        // kneesim-view writes nothing and takes no --out.
        if (c.program != "kneesim-view" && std::find(args.begin(), args.end(), "--out") == args.end()) {
            args.push_back("--out");
            args.push_back((tmp / "out").string());
        }
        const ProgramResult r = runProgram(c.program, args, (tmp / "log.txt").string(), 300);
        const std::string where =
            "RELIABILITY.md line " + std::to_string(c.line) + ": " + c.program + " " + c.arguments + "\n" + r.output;
        EXPECT_EQ(r.exitCode, c.exitCode) << where;
        EXPECT_NE(r.output.find(c.message), std::string::npos) << "no '" << c.message << "' in: " << where;
        if (c.exitCode == 2)  // bad input: nothing computed, nothing written beside --out
            for (const auto& e : fs::directory_iterator(tmp)) EXPECT_EQ(e.path().filename(), "log.txt") << where;
    }
}

// SIGINT 1.5 s into a 4 s CMC run: exit 130, the windows computed are written
// (states, optimizer rows and the summary agree on how many), the summary says
// interrupted, and the previous results stay as they were.
TEST(ProgramReliability, SigintDuringCmcKeepsTheWindowsComputedAndThePreviousResults) {
    const fs::path base = freshFolder("cmc_sigint");
    const fs::path out = base / "results";
    writeFile(out / "summary.md", "# an earlier run\n");
    writeFile(out / "states.sto", "earlier\n");
    // A run far longer than the test waits (30 s simulated; ~10-30 s of wall
    // time even on a fast machine), so the signal always lands mid-run.
    SpawnedProgram p("kneesim-cmc", {"--duration", "30", "--no-plots", "--out", out.string()},
                     (base / "log.txt").string());
    // 1.5 s in, and after the first progress line (10 windows done) on a slow
    // or loaded machine, so some windows are surely computed.
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    for (int i = 0; i < 6000 && p.output().find("t = ") == std::string::npos; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    p.signal(SIGINT);
    const auto signalled = std::chrono::steady_clock::now();
    const int code = p.wait(120);
    const double afterSignal_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - signalled).count();
    const std::string log = p.output();
    ASSERT_EQ(code, 130) << log;
    EXPECT_LT(afterSignal_s, 30.0) << "the run did not stop at the end of its window";
    EXPECT_NE(log.find("interrupted by SIGINT"), std::string::npos) << log;

    // The previous results, untouched.
    EXPECT_EQ(readFile(out / "summary.md"), "# an earlier run\n");
    EXPECT_EQ(readFile(out / "states.sto"), "earlier\n");
    EXPECT_FALSE(fs::exists(base / "results.previous"));

    const fs::path got = base / "results.interrupted";
    const nlohmann::json summary = nlohmann::json::parse(readFile(got / "summary.json"));
    EXPECT_EQ(summary["run_status"]["outcome"], "interrupted");
    EXPECT_EQ(summary["run_status"]["signal"], "SIGINT");
    EXPECT_EQ(summary["run_status"]["exit_code"], 130);
    EXPECT_NE(readFile(got / "summary.md").find("interrupted by SIGINT"), std::string::npos);
    const int windows = summary["windows"];
    const double simulated_s = summary["simulated_s"];
    EXPECT_LT(simulated_s, 30.0);
    const StoTable optimizer = readStoFile((got / "optimizer.sto").string());
    const StoTable states = readStoFile((got / "states.sto").string());
    ASSERT_GE(windows, 10);
    EXPECT_EQ(optimizer.numRows(), windows);
    {
        EXPECT_EQ(states.numRows(), windows);
        // Every row a solved window, the last one ending where the run stopped.
        for (double ok : optimizer.column("success")) EXPECT_EQ(ok, 1.0);
        EXPECT_NEAR(states.time(states.numRows() - 1), simulated_s, 1e-9);
        EXPECT_NEAR(simulated_s, 0.01 * windows, 1e-9);  // the default 10 ms window
    }
}

// A plot that fails is a warning, not a failed run: the plot scripts looked for
// in a folder that does not exist.
TEST(ProgramReliability, AFailedPlotIsAWarningAndTheRunStillSucceeds) {
    const fs::path base = freshFolder("plot_failure");
    ASSERT_EQ(::setenv("KNEESIM_TOOLS_DIR", (base / "no_such_tools").c_str(), 1), 0);
    const ProgramResult r = runProgram(
        "kneesim-laxity", {"--tests", "ap", "--angles", "30", "--steps", "2", "--out", (base / "out").string()},
        (base / "log.txt").string(), 300);
    ::unsetenv("KNEESIM_TOOLS_DIR");
    EXPECT_EQ(r.exitCode, 0) << r.output;
    EXPECT_NE(r.output.find("warning: plotting failed"), std::string::npos) << r.output;
    const nlohmann::json st = nlohmann::json::parse(readFile(base / "out" / "run.json"));
    EXPECT_EQ(st["outcome"], "succeeded");
    ASSERT_EQ(st["warnings"].size(), 1u);
    EXPECT_NE(st["warnings"][0].get<std::string>().find("plot_laxity.py"), std::string::npos);
}

// SIGTERM during the laxity suite: it stops after the load test in progress,
// writes the tests done, exits 143, and the previous results stay.
TEST(ProgramReliability, SigtermDuringTheLaxitySuiteWritesTheTestsDone) {
    const fs::path base = freshFolder("laxity_sigterm");
    const fs::path out = base / "results";
    writeFile(out / "summary.md", "# an earlier run\n");
    SpawnedProgram p("kneesim-laxity", {"--no-plots", "--out", out.string()}, (base / "log.txt").string());
    // After the first load test has started ("[1/22]": passive flexion done).
    for (int i = 0; i < 6000 && p.output().find("[1/") == std::string::npos; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    p.signal(SIGTERM);
    const int code = p.wait(120);
    const std::string log = p.output();
    ASSERT_EQ(code, 143) << log;
    EXPECT_EQ(readFile(out / "summary.md"), "# an earlier run\n");
    const fs::path got = base / "results.interrupted";
    const nlohmann::json summary = nlohmann::json::parse(readFile(got / "summary.json"));
    EXPECT_EQ(summary["run_status"]["signal"], "SIGTERM");
    EXPECT_NE(readFile(got / "summary.md").find("interrupted by SIGTERM"), std::string::npos);
    EXPECT_TRUE(fs::exists(got / "passive_flexion.sto"));  // the test finished before the signal
    EXPECT_EQ(log.find("[22/22] done"), std::string::npos) << "the suite ran to the end: " << log;
}

TEST(ProgramReliability, GaitWorkersRunTheSameSpanAsOneProcess) {
    // --cycle-fraction reaches the workers exactly (it went through
    // std::to_string's six decimals, so --jobs 2 ended at another time).
    const fs::path dir = freshFolder("gait_jobs");
    std::vector<std::string> common = {"--knees", "intact,kinematic", "--cycle-fraction", "0.1234567891", "--no-plots"};
    auto run = [&](const std::string& jobs, const fs::path& out) {
        std::vector<std::string> args = common;
        args.insert(args.end(), {"--jobs", jobs, "--out", out.string()});
        return test::runProgram("kneesim-gait", args, (dir / ("jobs" + jobs + ".log")).string());
    };
    const test::ProgramResult one = run("1", dir / "one"), two = run("2", dir / "two");
    ASSERT_EQ(one.exitCode, 0) << one.output;
    ASSERT_EQ(two.exitCode, 0) << two.output;
    for (const char* knee : {"intact", "kinematic"})
        EXPECT_EQ(readFile(dir / "one" / knee / "states.sto"), readFile(dir / "two" / knee / "states.sto")) << knee;
}
