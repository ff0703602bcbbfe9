// The loading study's configuration (LoadingStudy.h), its sensitivity cases
// (LoadingSensitivity.h) and the model overrides a sweep case carries
// (ModelOverride.h): the seed's numbers read from models/studies, and bad
// input named by file, key and value.
#include "kneesim/InputError.h"
#include "kneesim/LoadingReport.h"
#include "kneesim/LoadingSensitivity.h"
#include "kneesim/LoadingStudy.h"
#include "kneesim/ModelFile.h"
#include "kneesim/ModelOverride.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

using namespace kneesim;
namespace fs = std::filesystem;

namespace {

std::string slurp(const std::string& p) {
    std::ifstream f(p);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

// A copy of the default study (and its loads file) with one text replaced.
std::string variant(const std::string& name, const std::string& from, const std::string& to, bool inLoads = false) {
    const fs::path dir = fs::path(KNEESIM_TEST_TMP_DIR) / "loading_study" / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    const std::string studies = std::string(KNEESIM_MODEL_DIR) + "/studies";
    std::string study = slurp(studies + "/loading.toml"), loads = slurp(studies + "/chapter4_loads.toml");
    std::string& text = inLoads ? loads : study;
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    study = std::regex_replace(study, std::regex("flexion_study = \"knee_flexion.toml\""),
                               "flexion_study = \"" + studies + "/knee_flexion.toml\"");
    study = std::regex_replace(study, std::regex("loads = \"chapter4_loads.toml\""), "loads = \"loads.toml\"");
    std::ofstream(dir / "loading.toml") << study;
    std::ofstream(dir / "loads.toml") << loads;
    return (dir / "loading.toml").string();
}

std::string errorOf(const std::string& path) {
    try {
        loadLoadingStudy(path);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(LoadingStudy, TheDefaultStudyIsTheSeedsTwoConditionsAndNineteenBundles) {
    const LoadingStudy st = loadLoadingStudy(defaultLoadingStudyFile());
    ASSERT_EQ(st.conditions.size(), 2u);
    EXPECT_EQ(st.conditions[0].name, "elastic");
    EXPECT_EQ(st.conditions[0].quadricepsEvent, "extension");
    EXPECT_EQ(st.conditions[0].expectedQuadricepsSide, -1);
    EXPECT_EQ(st.conditions[1].name, "inertial");
    EXPECT_EQ(st.conditions[1].expectedQuadricepsSide, 1);
    EXPECT_EQ(st.baseline, "elastic");
    EXPECT_EQ(st.contrast, "inertial");
    EXPECT_EQ(st.analysis.lowPass_Hz, 6.0);
    EXPECT_EQ(st.analysis.filterOrder, 2);
    EXPECT_EQ(st.analysis.helicalStep_deg, 5.0);
    EXPECT_EQ(st.sensitivity.bundles.size(), 19u);
    EXPECT_EQ(st.sensitivity.referenceStrainIncrease, 0.01);
    EXPECT_EQ(st.sensitivity.stiffnessFactor, 2.0);
    // The bundles are exactly the model's (every one of them, once).
    const ModelSpec spec = loadModelSpec(st.flexion.modelFile);
    std::set<std::string> model, listed(st.sensitivity.bundles.begin(), st.sensitivity.bundles.end());
    for (const LigamentSpec& l : spec.ligaments) model.insert(l.name);
    EXPECT_EQ(listed, model);
    EXPECT_EQ(st.reference.at("anterior_tibia_flexed").first, "2.2");
    EXPECT_EQ(st.reference.at("anterior_tibia_flexed").second, "3.5");
    // The findings' thresholds (Figure 34's "slightly").
    EXPECT_EQ(st.findings.anteriorTibiaFlexed_mm[0], 1.0);
    EXPECT_EQ(st.findings.anteriorTibiaFlexed_mm[1], 5.0);
    EXPECT_EQ(st.findings.superiorPatellaFlexedAbove_mm, 0.0);
    EXPECT_EQ(st.findings.ptMomentArmSmallerFraction, 1.0);
    EXPECT_EQ(st.findings.quadricepsLeadMax_cycles, 0.25);
    ASSERT_EQ(st.figures.size(), 5u);
    EXPECT_EQ(st.figures[0].file, "kinematics_vs_flexion.png");
    EXPECT_EQ(st.figures[0].seedFigure, "Figure 35");
}

TEST(LoadingStudy, TheSensitivitySweepIs78CasesWithTheSeedsPerturbations) {
    const LoadingStudy st = loadLoadingStudy(defaultLoadingStudyFile());
    const std::vector<SweepCase> cases = loadingSensitivityCases(st);
    ASSERT_EQ(cases.size(), 78u);
    EXPECT_NO_THROW(validateSweepCases(cases, "test"));
    EXPECT_NO_THROW(checkSweepCasesAgainstModel(st, cases));
    int nominal = 0;
    for (const SweepCase& c : cases) nominal += c.modelOverrides.empty();
    EXPECT_EQ(nominal, 2);
    // The perturbations change exactly the named field by the seed's amount.
    const ModelSpec spec = loadModelSpec(st.flexion.modelFile);
    for (const SweepCase& c : cases) {
        if (c.modelOverrides.empty()) continue;
        ASSERT_EQ(c.modelOverrides.size(), 1u);
        const ModelOverride o = parseModelOverride(c.modelOverrides[0], "test");
        ModelSpec changed = spec;
        applyModelOverrides(changed, {o}, "test");
        const LigamentParams &a = spec.findLigament(o.bundle)->params, &b = changed.findLigament(o.bundle)->params;
        if (o.field == "reference_strain") {
            EXPECT_NEAR(b.referenceStrain - a.referenceStrain, 0.01, 1e-15) << c.id;
            EXPECT_EQ(b.stiffness_N, a.stiffness_N);
        } else {
            EXPECT_EQ(o.field, "stiffness");
            EXPECT_EQ(b.stiffness_N, 2 * a.stiffness_N) << c.id;
            EXPECT_EQ(b.referenceStrain, a.referenceStrain);
        }
    }
}

TEST(ModelOverride, SetAddAndScaleApplyToTheModelFilesValue) {
    ModelSpec spec = loadModelSpec(std::string(KNEESIM_MODEL_DIR) + "/knee/knee.toml");
    const LigamentParams before = spec.findLigament("LCL")->params;
    applyModelOverrides(
        spec,
        {parseModelOverride("LCL.stiffness*=3", "t"), parseModelOverride("LCL.reference_strain+=-0.02", "t"),
         parseModelOverride("aACL.damping=4", "t")},
        "t");
    EXPECT_EQ(spec.findLigament("LCL")->params.stiffness_N, 3 * before.stiffness_N);
    EXPECT_NEAR(spec.findLigament("LCL")->params.referenceStrain, before.referenceStrain - 0.02, 1e-15);
    EXPECT_EQ(spec.findLigament("aACL")->params.damping_Ns_per_m, 4);
}

TEST(ModelOverride, BadTextAnUnknownBundleOrAnOutOfBoundsResultIsNamed) {
    for (const char* bad : {"LCL", "LCL.stiffness", ".stiffness=1", "LCL.=1", "LCL.stiffness=abc", "LCL.stiffness*=nan",
                            "LCL.stiffness+=inf", "LCL.stiffness="}) {
        try {
            parseModelOverride(bad, "--set");
            ADD_FAILURE() << bad;
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find("--set"), std::string::npos) << e.what();
        }
    }
    ModelSpec spec = loadModelSpec(std::string(KNEESIM_MODEL_DIR) + "/knee/knee.toml");
    for (const char* bad : {"XYZ.stiffness*=2", "XYZ.stiffness=2", "LCL.colour*=2", "LCL.stiffness*=-1"}) {
        try {
            applyModelOverrides(spec, {parseModelOverride(bad, "case")}, "sweep case 7");
            ADD_FAILURE() << bad;
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find("sweep case 7"), std::string::npos) << e.what();
        }
    }
    try {
        applyModelOverrides(spec, {parseModelOverride("XYZ.stiffness*=2", "c")}, "c");
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("unknown ligament bundle 'XYZ'"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("LCL"), std::string::npos) << "lists the bundles: " << e.what();
    }
}

TEST(LoadingStudy, BadStudyFilesNameTheFileKeyAndProblem) {
    // A condition naming a load the loads file lacks.
    std::string e = errorOf(variant("unknown_load", "linear_forces = [\"inertial\"]", "linear_forces = [\"inertia\"]"));
    EXPECT_NE(e.find("no [linear_force.inertia]"), std::string::npos) << e;
    EXPECT_NE(e.find("loading.toml"), std::string::npos) << e;
    // A load without a body (the loads file's own reader names it).
    e = errorOf(variant("no_body", "loaded_body = \"tibia\"\nstation_m = [0.0, -0.35, 0.0]\ndirection = [-1.0",
                        "station_m = [0.0, -0.35, 0.0]\ndirection = [-1.0", true));
    EXPECT_NE(e.find("loaded_body"), std::string::npos) << e;
    EXPECT_NE(e.find("loads.toml"), std::string::npos) << e;
    // A non-finite coefficient.
    e = errorOf(variant("nan_coefficient", "stiffness_N_per_deg = -4.0", "stiffness_N_per_deg = nan", true));
    EXPECT_NE(e.find("stiffness_N_per_deg"), std::string::npos) << e;
    EXPECT_NE(e.find("finite"), std::string::npos) << e;
    // Analysis settings.
    e = errorOf(variant("bad_band", "flexed_deg = [30.0, 45.0]", "flexed_deg = [45.0, 30.0]"));
    EXPECT_NE(e.find("flexed_deg"), std::string::npos) << e;
    e = errorOf(variant("bad_event", "quadriceps_event = \"flexion\"", "quadriceps_event = \"bending\""));
    EXPECT_NE(e.find("quadriceps_event"), std::string::npos) << e;
    e = errorOf(variant("bad_pair", "contrast = \"inertial\"", "contrast = \"gravity\""));
    EXPECT_NE(e.find("gravity"), std::string::npos) << e;
    e = errorOf(variant("typo", "low_pass_Hz = 6.0", "lowpass_Hz = 6.0"));
    EXPECT_NE(e.find("lowpass_Hz"), std::string::npos) << e;
    // The findings' thresholds are required, checked and closed to unknown keys.
    e = errorOf(variant("no_band", "anterior_tibia_flexed_mm = [1.0, 5.0]\n", ""));
    EXPECT_NE(e.find("anterior_tibia_flexed_mm"), std::string::npos) << e;
    EXPECT_NE(e.find("missing"), std::string::npos) << e;
    e = errorOf(
        variant("reversed_band", "anterior_tibia_flexed_mm = [1.0, 5.0]", "anterior_tibia_flexed_mm = [5.0, 1.0]"));
    EXPECT_NE(e.find("low < high"), std::string::npos) << e;
    e = errorOf(variant("zero_window", "quadriceps_lead_max_cycles = 0.25", "quadriceps_lead_max_cycles = 0.0"));
    EXPECT_NE(e.find("quadriceps_lead_max_cycles"), std::string::npos) << e;
    e = errorOf(variant("unknown_finding", "[findings]\n", "[findings]\nslightly = 0.3\n"));
    EXPECT_NE(e.find("slightly"), std::string::npos) << e;
    e = errorOf(variant("no_findings", "[findings]\n", "[finding]\n"));
    EXPECT_NE(e.find("finding"), std::string::npos) << e;
    e = errorOf(variant("no_figures", "[[figure]]", "[[figures]]"));
    EXPECT_NE(e.find("figures"), std::string::npos) << e;
}

namespace {
// A condition's analysis by hand: flexed-band means and one flexed helical step
// (the comparison reads nothing else of a run).
LoadingConditionResult handMadeCondition(const std::string& name, double anterior_mm, double patella_mm,
                                         double ptMomentArm_mm, double lead_s) {
    LoadingConditionResult r;
    r.condition = name;
    LoadingAnalysis& a = r.analysis;
    a.analysed = true;
    a.flexed.samples = a.extended.samples = 10;
    a.flexed.anterior_m = 1e-3 * anterior_mm;
    a.flexed.superiorPatella_m = 1e-3 * patella_mm;
    LoadingHelicalStep h;
    h.step.direction = 1;
    h.step.fromAngle_rad = 35 * SimTK::Pi / 180;
    h.midFlexion_deg = 37.5;
    h.ptMomentArm_m = 1e-3 * ptMomentArm_mm;
    a.axes.push_back(h);
    a.quadricepsLead_s = lead_s;
    return r;
}
}  // namespace

TEST(LoadingReport, TheFindingsAreCheckedAgainstTheStudyFilesThresholds) {
    LoadingStudy st = loadLoadingStudy(defaultLoadingStudyFile());
    // Inertial - elastic: +2.2 mm anterior, +0.9 mm patella (the seed's model),
    // PT moment arm 40 -> 36 mm; elastic peaks 0.1 s before extension, inertial
    // 0.1 s after flexion (a quarter cycle at 0.5 Hz is 0.5 s).
    const LoadingConditionResult el = handMadeCondition("elastic", -1.0, 10.0, 40.0, -0.1);
    const LoadingConditionResult in = handMadeCondition("inertial", 1.2, 10.9, 36.0, 0.1);
    LoadingComparison c = compareLoading(st, el, in);
    ASSERT_EQ(c.checks.size(), 5u);
    for (const LoadingCheck& k : c.checks) EXPECT_TRUE(k.passed) << k.finding << ": " << k.measured;
    EXPECT_NEAR(c.rows[0].kneesim, 2.2, 1e-9);
    EXPECT_NE(c.checks[0].finding.find("1.0 to 5.0 mm"), std::string::npos) << c.checks[0].finding;

    // The same runs against other thresholds: each check follows its key.
    st.findings.anteriorTibiaFlexed_mm[0] = 2.5;    // 2.2 mm is now too little
    st.findings.superiorPatellaFlexedAbove_mm = 1;  // 0.9 mm is now too little
    st.findings.quadricepsLeadMax_cycles = 0.04;    // 0.08 s: 0.1 s is not "slightly"
    c = compareLoading(st, el, in);
    EXPECT_FALSE(c.checks[0].passed) << c.checks[0].finding;
    EXPECT_TRUE(c.checks[1].passed);
    EXPECT_FALSE(c.checks[2].passed) << c.checks[2].finding;
    EXPECT_FALSE(c.checks[3].passed) << c.checks[3].finding;
    EXPECT_FALSE(c.checks[4].passed) << c.checks[4].finding;
    // A larger moment arm under the contrast fails whatever the fraction.
    const LoadingConditionResult in2 = handMadeCondition("inertial", 1.2, 10.9, 44.0, 0.1);
    st.findings.ptMomentArmSmallerFraction = 0.5;
    EXPECT_FALSE(compareLoading(st, el, in2).checks[1].passed);
}

TEST(LoadingStudy, ASweepCaseNamingAnUnknownBundleIsRefusedBeforeAnyRun) {
    LoadingStudy st = loadLoadingStudy(defaultLoadingStudyFile());
    st.sensitivity.bundles.push_back("ACLL");
    try {
        checkSweepCasesAgainstModel(st, loadingSensitivityCases(st));
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("ACLL"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("elastic.ACLL"), std::string::npos) << "names the case: " << e.what();
    }
}
