// Bad input to CMC (library and the kneesim-cmc program): each names the input
// and, where there is one, the time; the program exits non-zero and keeps what
// it computed.
#include "kneesim/CmcRecorder.h"
#include "kneesim/InputError.h"
#include "kneesim/StoTable.h"
#include "kneesim/KneeFlexionStudy.h"
#include "kneesim/KneeFlexionTask.h"
#include "kneesim/ModelFile.h"
#include "kneesim/MuscleCmc.h"

#include "program/SpawnedProgram.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

using namespace kneesim;

namespace {
const std::string kModel = std::string(KNEESIM_MODEL_DIR) + "/lower_limb/lower_limb.toml";
const std::string kTmp = std::string(KNEESIM_TEST_TMP_DIR) + "/cmc_inputs";

struct Result {
    int exitCode;
    std::string output;
};
// The program run from an argument vector (no shell): `args` split at spaces
// (the test's paths have none), stdout and stderr captured together.
Result runProgram(const std::string& args) {
    std::filesystem::create_directories(kTmp);
    std::vector<std::string> argv;
    std::istringstream in(args + " --no-plots");
    for (std::string a; in >> a;) argv.push_back(a);
    // One log per test: CTest runs this file's tests in parallel, and a shared
    // log file mixed two programs' output (a test then missed its message).
    const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
    const test::ProgramResult r =
        test::runProgram("kneesim-cmc", argv, kTmp + "/" + std::string(info ? info->name() : "out") + ".log.txt");
    return {r.exitCode, r.output};
}
std::string writeKneeTargets(const std::string& name, double duration_s, int nanRow) {
    std::filesystem::create_directories(kTmp);
    const std::string p = kTmp + "/" + name;
    std::ofstream f(p);
    f << "targets\nversion=1\ninDegrees=yes\nendheader\ntime\tknee_flexion\n";
    for (int i = 0; i * 0.01 <= duration_s + 1e-9; ++i) {
        f << i * 0.01 << "\t";
        if (i == nanRow)
            f << "nan\n";
        else
            f << 25 - 20 * std::cos(SimTK::Pi * i * 0.01) << "\n";
    }
    return p;
}
}  // namespace

TEST(MuscleCmcInputs, UnknownCoordinateNamesTheModelAndListsTheCoordinates) {
    KneeModel model(loadModelSpec(kModel));
    MuscleCmcTarget t;
    t.coordinate = "knee_angle_r";  // OpenSim's name, not this model's
    t.trajectory = std::make_shared<SimTK::Function::Constant>(0.0, 1);
    try {
        MuscleCmc cmc(model, {t});
        FAIL() << "no error";
    } catch (const InputError& e) {
        const std::string w = e.what();
        EXPECT_NE(w.find("lower_limb.toml"), std::string::npos) << w;
        EXPECT_NE(w.find("knee_angle_r"), std::string::npos) << w;
        EXPECT_NE(w.find("knee_flexion"), std::string::npos) << w;  // the list of what exists
    }
}

TEST(MuscleCmcInputs, NonPositiveGainsAreRefused) {
    KneeModel model(loadModelSpec(kModel));
    MuscleCmcTarget t;
    t.coordinate = "knee_flexion";
    t.trajectory = std::make_shared<SimTK::Function::Constant>(0.0, 1);
    t.kp = 0;
    try {
        MuscleCmc cmc(model, {t});
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("knee_flexion"), std::string::npos) << e.what();
    }
}

TEST(MuscleCmcInputs, ProgramRejectsAShortOrNaNTimeSeriesAndBadGains) {
    const Result shortSeries =
        runProgram("--duration 2 --targets " + writeKneeTargets("short.mot", 1.0, -1) + " --out " + kTmp + "/short");
    EXPECT_EQ(shortSeries.exitCode, 2) << shortSeries.output;
    EXPECT_NE(shortSeries.output.find("short.mot"), std::string::npos) << shortSeries.output;
    EXPECT_NE(shortSeries.output.find("2 s"), std::string::npos) << shortSeries.output;

    const Result nan =
        runProgram("--duration 1 --targets " + writeKneeTargets("nan.mot", 1.0, 50) + " --out " + kTmp + "/nan");
    EXPECT_EQ(nan.exitCode, 2) << nan.output;
    EXPECT_NE(nan.output.find("knee_flexion"), std::string::npos) << nan.output;
    EXPECT_NE(nan.output.find("0.5 s"), std::string::npos) << nan.output;

    const Result gains = runProgram("--kp -5 --out " + kTmp + "/gains");
    EXPECT_EQ(gains.exitCode, 2) << gains.output;
    EXPECT_NE(gains.output.find("--kp"), std::string::npos) << gains.output;
}

TEST(MuscleCmcInputs, AnInfeasibleWindowWithoutReservesFailsWithItsTimeAndKeepsTheResults) {
    // Plain capacities and no reserves: nothing extends the knee (the vastii act
    // on the patella only), so the optimization is infeasible at once.
    // A failed run's results go to OUT.failed (RELIABILITY.md); OUT is left alone.
    const std::string out = kTmp + "/infeasible", failed = out + ".failed";
    std::filesystem::remove_all(out);
    std::filesystem::remove_all(failed);
    const Result r = runProgram("--capacity plain --reserve 0 --duration 0.5 --out " + out);
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_NE(r.output.find("t = 0 s"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("infeasible"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("no reserve actuators"), std::string::npos) << r.output;
    EXPECT_TRUE(std::filesystem::exists(failed + "/summary.md"));
    EXPECT_TRUE(std::filesystem::exists(failed + "/tracking.sto"));
    EXPECT_FALSE(std::filesystem::exists(out));
    std::ifstream md(failed + "/summary.md");
    std::stringstream ss;
    ss << md.rdbuf();
    EXPECT_NE(ss.str().find("FAILED"), std::string::npos);
}

namespace {
// A knee target that turns NaN from t_bad on (a corrupt input discovered late).
struct TurnsNaN : SimTK::Function {
    double tBad;
    explicit TurnsNaN(double t) : tBad(t) {}
    double calcValue(const SimTK::Vector& x) const override { return x[0] >= tBad ? NAN : 5 * SimTK::Pi / 180; }
    double calcDerivative(const SimTK::Array_<int>&, const SimTK::Vector& x) const override {
        return x[0] >= tBad ? NAN : 0.0;
    }
    int getArgumentSize() const override { return 1; }
    int getMaxDerivativeOrder() const override { return 3; }
};
}  // namespace

TEST(MuscleCmcInputs, AMidRunFailureNamesItsTimeAndKeepsTheWindowsBeforeIt) {
    KneeModel model(loadModelSpec(kModel));
    KneeFlexionTaskOptions o = loadKneeFlexionStudy(std::string(KNEESIM_MODEL_DIR) + "/studies/knee_flexion.toml").task;
    std::vector<MuscleCmcTarget> targets = setUpKneeFlexionTask(model, o);
    targets[0].trajectory = std::make_shared<TurnsNaN>(0.055);  // the window at 0.05 s looks ahead to 0.06 s (Eq 17)
    MuscleCmc cmc(model, targets);
    SimTK::State s = kneeFlexionTaskInitialState(model, o, &targets);
    CmcRecorder rec(model, cmc);
    cmc.initializeActivations(s);
    try {
        cmc.run(s, 0.2, [&](const SimTK::State& st, const MuscleCmcWindow& w) { rec.record(st, w, 0.0); });
        FAIL() << "no error";
    } catch (const CmcError& e) {
        EXPECT_NEAR(e.time(), 0.05, 1e-9);
        EXPECT_NE(std::string(e.what()).find("knee_flexion"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("t = 0.05 s"), std::string::npos) << e.what();
    }
    // Windows 0-4 solved, then the failing one is recorded as such.
    ASSERT_EQ(rec.numWindows(), 6);
    const std::string dir = kTmp + "/midrun";
    std::filesystem::remove_all(dir);
    rec.write(dir);
    const StoTable opt = readStoFile(dir + "/optimizer.sto");
    ASSERT_EQ(opt.numRows(), 6);
    const std::vector<double> ok = opt.column("success");
    for (int i = 0; i < 5; ++i) EXPECT_EQ(ok[i], 1.0) << i;
    EXPECT_EQ(ok[5], 0.0);
}

TEST(MuscleCmcInputs, TargetsFromAFileSetTheStartingPosture) {
    // A motion file that starts at 20 deg (not the built-in sine's 5 deg): the
    // run starts there, so the first window has no error to correct.
    std::filesystem::create_directories(kTmp);
    const std::string p = kTmp + "/start20.mot";
    {
        std::ofstream f(p);
        f << "targets\nversion=1\ninDegrees=yes\nendheader\ntime\tknee_flexion\n";
        for (int i = 0; i <= 30; ++i) f << i * 0.01 << "\t" << 20 + 10 * std::sin(SimTK::Pi * i * 0.01) << "\n";
    }
    const std::string out = kTmp + "/start20";
    const Result r = runProgram("--duration 0.2 --targets " + p + " --out " + out);
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const StoTable tr = readStoFile(out + "/tracking.sto");
    EXPECT_NEAR(tr.column("knee_flexion_value")[0], 20.0, 1e-6);
    EXPECT_LT(std::abs(tr.column("knee_flexion_error")[0]), 1e-6);
    double worst = 0;
    for (double e : tr.column("knee_flexion_error")) worst = std::max(worst, std::abs(e));
    EXPECT_LT(worst, 1.0);  // deg
}

TEST(MuscleCmcInputs, ADivergedRunStopsWithTheCoordinateAndItsError) {
    // A target that jumps 60 deg at t = 0.05 s: no muscle can follow in one
    // window, the error passes the 0.5 rad limit and the run stops, by name.
    struct Jump : SimTK::Function {
        double calcValue(const SimTK::Vector& x) const override { return (x[0] < 0.05 ? 5.0 : 65.0) * SimTK::Pi / 180; }
        double calcDerivative(const SimTK::Array_<int>&, const SimTK::Vector&) const override { return 0; }
        int getArgumentSize() const override { return 1; }
        int getMaxDerivativeOrder() const override { return 3; }
    };
    KneeModel model(loadModelSpec(kModel));
    KneeFlexionTaskOptions o = loadKneeFlexionStudy(std::string(KNEESIM_MODEL_DIR) + "/studies/knee_flexion.toml").task;
    std::vector<MuscleCmcTarget> targets = setUpKneeFlexionTask(model, o);
    targets[0].trajectory = std::make_shared<Jump>();
    MuscleCmc cmc(model, targets);
    SimTK::State s = kneeFlexionTaskInitialState(model, o, &targets);
    cmc.initializeActivations(s);
    try {
        cmc.run(s, 0.3);
        FAIL() << "no error";
    } catch (const CmcError& e) {
        const std::string w = e.what();
        EXPECT_NE(w.find("tracking diverged"), std::string::npos) << w;
        EXPECT_NE(w.find("knee_flexion"), std::string::npos) << w;
        EXPECT_NEAR(e.time(), 0.05, 1e-9);
    }
}

TEST(MuscleCmcInputs, ModelChangesReachTheRunAndItsSummaryAndAReplayAppliesThemAgain) {
    // kneesim-cmc takes the programs' one --remove/--set grammar; the summary
    // records the changes and kneesim-pressure-map rebuilds the changed model.
    const std::string out = kTmp + "/changed";
    std::filesystem::remove_all(out);
    const Result r = runProgram(
        "--duration 0.05 --remove aCM --set LCL.stiffness*=2 --set pPCL.reference_strain+=0.01 "
        "--out " +
        out);
    ASSERT_EQ(r.exitCode, 0) << r.output;
    std::ifstream js(out + "/summary.json");
    const nlohmann::json s = nlohmann::json::parse(js);
    EXPECT_EQ(s["model_changes"]["remove"], nlohmann::json::array({"aCM"}));
    EXPECT_EQ(s["model_changes"]["set"], nlohmann::json::array({"LCL.stiffness*=2", "pPCL.reference_strain+=0.01"}));
    std::ifstream md(out + "/summary.md");
    std::stringstream text;
    text << md.rdbuf();
    EXPECT_NE(text.str().find("Model changed: removed aCM"), std::string::npos) << text.str();
    // The ligament table has no aCM column: the run was of the changed model.
    const StoTable ligaments = readStoFile(out + "/ligament_forces.sto");
    for (const std::string& l : ligaments.labels()) EXPECT_EQ(l.find("aCM"), std::string::npos) << l;
    const test::ProgramResult maps = test::runProgram("kneesim-pressure-map", {out, "--times", "0.05", "--no-plots"},
                                                      kTmp + "/changed_maps.log.txt");
    EXPECT_EQ(maps.exitCode, 0) << maps.output;
    EXPECT_TRUE(std::filesystem::exists(out + "/pressure_maps/index.json")) << maps.output;
}
