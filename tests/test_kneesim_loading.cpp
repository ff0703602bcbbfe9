// kneesim-loading end to end (short runs): bad input refused before any work
// (exit 2, the input named, nothing written), a short condition run and its
// files, and the sensitivity sweep through worker processes: one folder per
// case, the manifest, --jobs, --resume.
#include "kneesim/StoTable.h"
#include "program/SpawnedProgram.h"
#include "program/TestFolder.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>

using namespace kneesim;
namespace fs = std::filesystem;

namespace {

test::ProgramResult loading(const std::vector<std::string>& args, const fs::path& dir, double timeout_s = 300) {
    return test::runProgram("kneesim-loading", args, (dir / "log.txt").string(), timeout_s);
}

// The default study with its paths made absolute and one replacement.
std::string studyVariant(const fs::path& dir, const std::string& from, const std::string& to,
                         const std::string& loadsFrom = "", const std::string& loadsTo = "") {
    const std::string studies = std::string(KNEESIM_MODEL_DIR) + "/studies";
    std::string study = test::readFile(studies + "/loading.toml");
    std::string loads = test::readFile(studies + "/chapter4_loads.toml");
    if (!from.empty()) {
        const size_t at = study.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        study.replace(at, from.size(), to);
    }
    if (!loadsFrom.empty()) loads = std::regex_replace(loads, std::regex(loadsFrom), loadsTo);
    study = std::regex_replace(study, std::regex("\"knee_flexion.toml\""), "\"" + studies + "/knee_flexion.toml\"");
    study = std::regex_replace(study, std::regex("\"chapter4_loads.toml\""), "\"loads.toml\"");
    test::writeFile(dir / "loads.toml", loads);
    test::writeFile(dir / "loading.toml", study);
    return (dir / "loading.toml").string();
}

nlohmann::json readJson(const fs::path& p) {
    std::ifstream in(p);
    return nlohmann::json::parse(in);
}

}  // namespace

TEST(KneesimLoading, AnUnknownBundleInSetIsBadInputBeforeAnyWindow) {
    const fs::path dir = test::freshFolder("loading_bad_set");
    const test::ProgramResult r = loading(
        {"--condition", "elastic", "--set", "ACLL.stiffness*=2", "--duration", "0.2", "--out", (dir / "out").string()},
        dir);
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_NE(r.output.find("unknown ligament bundle 'ACLL'"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(KneesimLoading, AnUnknownConditionAndAnUnwritableFolderAreBadInput) {
    const fs::path dir = test::freshFolder("loading_bad_condition");
    test::ProgramResult r = loading({"--condition", "gravity", "--out", (dir / "out").string()}, dir);
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_NE(r.output.find("no condition 'gravity' (conditions: elastic, inertial)"), std::string::npos) << r.output;
    test::writeFile(dir / "a_file", "x");
    r = loading({"--out", (dir / "a_file" / "out").string()}, dir);
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_NE(r.output.find("a_file"), std::string::npos) << r.output;
}

TEST(KneesimLoading, ALoadOnABodyTheModelLacksIsBadInputNamingIt) {
    const fs::path dir = test::freshFolder("loading_bad_body");
    const std::string study = studyVariant(dir, "", "", "loaded_body = \"tibia\"", "loaded_body = \"shank\"");
    const test::ProgramResult r = loading(
        {"--study", study, "--condition", "elastic", "--duration", "0.2", "--out", (dir / "out").string()}, dir);
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_NE(r.output.find("'shank'"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("elastic"), std::string::npos) << "names the load: " << r.output;
}

TEST(KneesimLoading, ASweepNamingAnUnknownBundleRunsNoCase) {
    const fs::path dir = test::freshFolder("loading_bad_sweep");
    const std::string study = studyVariant(dir, "bundles = [\"aACL\",", "bundles = [\"aACL\", \"ACLL\",");
    const test::ProgramResult r = loading({"--study", study, "--sensitivity", "--out", (dir / "out").string()}, dir);
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_NE(r.output.find("ACLL"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(KneesimLoading, AShortConditionWritesItsTablesAnalysisAndSpeed) {
    const fs::path dir = test::freshFolder("loading_short");
    const fs::path out = dir / "out";
    const test::ProgramResult r =
        loading({"--condition", "elastic", "--duration", "0.4", "--no-plots", "--out", out.string()}, dir);
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_NE(r.output.find("the whole run is analysed"), std::string::npos) << "warns about the short span";
    EXPECT_NE(r.output.find("wall-s per simulated s"), std::string::npos) << r.output;
    for (const char* f :
         {"states.sto", "tracking.sto", "filtered_kinematics.sto", "helical_axes.sto", "summary.json", "summary.md"})
        EXPECT_TRUE(fs::exists(out / "elastic" / f)) << f;
    const nlohmann::json s = readJson(out / "elastic" / "summary.json");
    EXPECT_TRUE(s["analysed"].get<bool>());
    EXPECT_NEAR(s["simulated_s"].get<double>(), 0.4, 1e-6);
    EXPECT_GT(s["extended"]["samples"].get<int>(), 0);
    EXPECT_TRUE(s["wall_s_per_simulated_s"].is_number());
    // Pressure maps at peak flexion and peak total contact
    // force: at the states.sto row of largest knee_flexion, and carrying the
    // force contact.sto recorded there (the recorder's own evaluation during
    // the run; the map re-poses from states.sto's 10 digits, hence 1e-6).
    ASSERT_EQ(s["pressure_maps"].size(), 2u) << s["pressure_maps"];
    EXPECT_EQ(s["pressure_maps"][0]["label"], "peak_flexion");
    EXPECT_EQ(s["pressure_maps"][1]["label"], "peak_total");
    const StoTable states = readStoFile((out / "elastic" / "states.sto").string());
    // (An unloaded plane's centre of pressure is NaN in contact.sto.)
    const StoTable contact = readStoFile((out / "elastic" / "contact.sto").string(), NonFiniteValues::Keep);
    const std::vector<double> flex = states.column("knee_flexion");
    const int peak = int(std::max_element(flex.begin(), flex.end()) - flex.begin());
    EXPECT_NEAR(s["pressure_maps"][0]["time_s"].get<double>(), states.time(peak), 1e-12);
    double total = 0, best = 0;
    for (int r = 0; r < contact.numRows(); ++r) {
        double f = 0;  // every plane's force (plateaus and, where the model has them, the eminence's)
        for (const std::string& label : contact.labels())
            if (label.size() > 6 && label.compare(label.size() - 6, 6, "_force") == 0) f += contact.column(label)[r];
        if (std::abs(contact.time(r) - states.time(peak)) < 1e-9) total = f;
        best = std::max(best, f);
    }
    ASSERT_GT(total, 100);
    EXPECT_NEAR(s["pressure_maps"][0]["total_force_N"].get<double>(), total, 1e-6 * total);
    EXPECT_NEAR(s["pressure_maps"][1]["total_force_N"].get<double>(), best, 1e-6 * best);
    for (const char* f : {"index.json", "peak_flexion.csv", "peak_flexion.json", "peak_total.csv"})
        EXPECT_TRUE(fs::exists(out / "elastic" / "pressure_maps" / f)) << f;
    std::ifstream md(out / "elastic" / "summary.md");
    const std::string text((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("pressure_maps/peak_flexion.csv"), std::string::npos) << text;
}

TEST(KneesimLoading, TheSweepWritesOneFolderPerCaseAManifestAndResumes) {
    const fs::path dir = test::freshFolder("loading_sweep");
    const fs::path out = dir / "out";
    const std::string study =
        studyVariant(dir, "bundles = [\"aACL\",", "bundles = [\"LCL\"]\nold_bundles = [\"aACL\",");
    // The variant keeps the old list under another key: strip it.
    std::string text = test::readFile(study);
    text = std::regex_replace(text, std::regex("old_bundles = \\[[^\\]]*\\]\n"), "");
    test::writeFile(study, text);
    test::ProgramResult r = loading(
        {"--study", study, "--sensitivity", "--jobs", "2", "--duration", "0.15", "--no-plots", "--out", out.string()},
        dir, 600);
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_NE(r.output.find("6/6 done, 0 failed, 0 running"), std::string::npos) << r.output;
    const nlohmann::json m = readJson(out / "manifest.json");
    ASSERT_EQ(m["cases"].size(), 6u);
    for (const nlohmann::json& c : m["cases"]) {
        EXPECT_EQ(c["status"], "done") << c.dump();
        EXPECT_TRUE(fs::exists(out / c["folder"].get<std::string>() / "summary.json")) << c.dump();
        EXPECT_TRUE(fs::exists(out / c["folder"].get<std::string>() / "run.json")) << c.dump();
    }
    EXPECT_EQ(m["cases"][1]["model_overrides"][0], "LCL.reference_strain+=0.01");
    const std::string csv = test::readFile(out / "sensitivity.csv");
    EXPECT_NE(csv.find("elastic,LCL,stiffness,1"), std::string::npos) << csv;
    EXPECT_NE(csv.find("inertial,LCL,reference_strain,1"), std::string::npos) << csv;
    // 0.15 s reaches the extended band only: flexed values are nan, extended ones numbers.
    const nlohmann::json sj = readJson(out / "sensitivity.json");
    ASSERT_EQ(sj["rows"].size(), 4u);
    for (const nlohmann::json& row : sj["rows"]) {
        EXPECT_TRUE(row["extended_anterior_tibia_mm"].is_number()) << row.dump();
        EXPECT_TRUE(row["flexed_anterior_tibia_mm"].is_null()) << row.dump();
    }

    // --resume: every case is taken from the earlier sweep, none runs again.
    r = loading(
        {"--study", study, "--sensitivity", "--resume", "--duration", "0.15", "--no-plots", "--out", out.string()}, dir,
        120);
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_NE(r.output.find("(6 resumed)"), std::string::npos) << r.output;
    EXPECT_EQ(readJson(out / "manifest.json")["resumed"], 6);
    EXPECT_TRUE(fs::exists(dir / "out.previous" / "manifest.json"));  // the earlier sweep kept
}
