// The Chapter 3 laxity protocols as physics: ACL deficiency, primary restraints
// (Table 6), load-displacement shape, solver-setting independence, plausibility
// against the seed's literature, passive flexion (PCL tightening), and bad input.
// Each check can fail; none compares against numbers this model produced.
#include "kneesim/InputError.h"
#include "kneesim/LaxityLiterature.h"
#include "kneesim/LaxityProtocol.h"
#include "kneesim/LaxityReport.h"
#include "kneesim/LaxityStudy.h"
#include "kneesim/ModelFile.h"

#include "program/SpawnedProgram.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <sstream>
#include <utility>

using namespace kneesim;

namespace {

const std::string kKnee = std::string(KNEESIM_MODEL_DIR) + "/knee/knee.toml";

// The seed's protocol (conditions, angles, loads, solver options): the study file.
const LaxityStudy& seedStudy() {
    static const LaxityStudy study = loadLaxityStudy(std::string(KNEESIM_MODEL_DIR) + "/studies/laxity.toml");
    return study;
}
LaxityOptions seedOptions() {
    return seedStudy().options;
}

LaxityRig& intactRig() {
    static LaxityRig rig(prepareLaxitySpec(loadModelSpec(kKnee), seedStudy().conditions, "test"));
    return rig;
}

// Intact-knee curves with default options, computed once per (test, angle):
// the whole seed set is ~1 s, and several tests below read the same curves.
const LoadCurve& intactCurve(LaxityTest t, double angle_deg) {
    static std::map<std::pair<int, double>, LoadCurve> cache;
    const auto key = std::make_pair(int(t), angle_deg);
    auto it = cache.find(key);
    if (it == cache.end()) it = cache.emplace(key, intactRig().runLoadTest(t, angle_deg, seedOptions())).first;
    return it->second;
}

// The published bands (models/studies/laxity_literature.toml, named by the study).
const LaxityLiterature& literature() {
    static const LaxityLiterature lit = loadLaxityLiterature(seedStudy().literatureFile);
    return lit;
}

// Passive flexion with the seed's options, run once (two tests read it).
const PassiveFlexionResult& passiveFlexion() {
    static const PassiveFlexionResult r = intactRig().runPassiveFlexion(seedOptions());
    return r;
}

// A band check as the tests hold it: the literature file must have a band at
// the angle, and the value must be in it unless known_outside lists it, and
// outside it if listed (so the list stays true).
void expectBandOrListed(const BandCheck& c) {
    ASSERT_TRUE(c.hasBand) << literature().file << " has no band for " << c.quantity << " at " << c.flexion_deg
                           << " deg (the suite runs that angle)";
    const std::string band = "[" + std::to_string(c.band.lower()) + ", " + std::to_string(c.band.upper()) + "]";
    if (c.known) {
        EXPECT_NE(c.verdict, BandVerdict::InBand)
            << c.quantity << " at " << c.flexion_deg << " deg is back in its band " << band << " (" << c.value
            << "): remove it from known_outside in " << literature().file;
        // A listed deviation may not drift unnoticed: it stays within 10 % (at
        // least 0.2 mm or deg) of the value the file records for it.
        EXPECT_NEAR(c.value, c.known->measured, std::max(0.2, 0.1 * std::abs(c.known->measured)))
            << c.quantity << " at " << c.flexion_deg << " deg moved from the recorded " << c.known->measured
            << ": review the change and its reason in " << literature().file;
    } else
        EXPECT_EQ(c.verdict, BandVerdict::InBand)
            << c.quantity << " at " << c.flexion_deg << " deg: " << c.value << " is " << bandVerdictName(c.verdict)
            << ", outside " << band << " (" << c.band.source << ")";
}

bool isAcl(const std::string& b) {
    return b == "aACL" || b == "pACL";
}
bool isPcl(const std::string& b) {
    return b == "aPCL" || b == "pPCL";
}

double peakLoad(LaxityTest t) {
    const LaxityOptions o = seedOptions();
    return t == LaxityTest::AnteriorPosterior  ? o.apPeakForce_N
           : t == LaxityTest::InternalExternal ? o.iePeakTorque_Nm
                                               : o.vvPeakTorque_Nm;
}

}  // namespace

// Every peak of every load test at every angle the suite runs (AP, IE, VV, and
// the coupled rotation under the anterior force) against its published band,
// through the same checks the summary marks (laxityBandChecks). The model's
// known deviations are listed in the literature file; the ready-to-paste list
// of this run is printed (after a geometry change, paste it over the file's).
TEST(LaxityProtocol, EveryPeakIsInItsLiteratureBandOrAKnownDeviation) {
    LaxitySuiteResults r;
    r.literature = literature();
    for (LaxityTest t : {LaxityTest::AnteriorPosterior, LaxityTest::InternalExternal, LaxityTest::VarusValgus})
        for (double a : seedStudy().angles_deg.at(t)) {
            r.curves.push_back(intactCurve(t, a));
            ASSERT_TRUE(r.curves.back().ok) << laxityTestName(t) << " at " << a << ": " << r.curves.back().failure;
        }
    const std::vector<BandCheck> checks = laxityBandChecks(r);
    size_t expected = 0;
    for (LaxityTest t : {LaxityTest::AnteriorPosterior, LaxityTest::InternalExternal, LaxityTest::VarusValgus})
        expected += (t == LaxityTest::AnteriorPosterior ? 3 : 2) * seedStudy().angles_deg.at(t).size();
    ASSERT_EQ(checks.size(), expected);
    for (const BandCheck& c : checks) expectBandOrListed(c);
    std::printf("known_outside of this run (paste into %s):\n%s", literature().file.c_str(),
                knownOutsideToml(checks).c_str());
}

// Coupled rotation: with the study's point of application
// (the seed's Figure 19 offset), an anterior force brings internal rotation at
// every AP angle, the sign of the literature, whatever its size.
TEST(LaxityProtocol, AnAnteriorForceBringsCoupledInternalRotationAtEveryAngle) {
    for (double a : seedStudy().angles_deg.at(LaxityTest::AnteriorPosterior)) {
        const LoadCurve& c = intactCurve(LaxityTest::AnteriorPosterior, a);
        ASSERT_TRUE(c.ok) << c.failure;
        ASSERT_GT(c.steps.back().load, 0.0);
        EXPECT_GT(c.steps.back().coupledRotation_deg, 0.0) << a << " deg: external, the literature's is internal";
    }
}

// The tibia's anterior position in the femur (mm) under the peak posterior
// force: the first load step (the steps ascend from -peak).
static double posteriorLimit_mm(const LoadCurve& c) {
    return 1000.0 * c.steps.front().coordinates.translation_m[0];
}

TEST(LaxityProtocol, RemovingTheAclAtLeastDoublesAnteriorTranslationAt30) {
    LaxityOptions o = seedOptions();
    const LoadCurve& intact = intactCurve(LaxityTest::AnteriorPosterior, 30);
    ModelSpec def = loadModelSpec(kKnee);
    removeLigament(def, "aACL", "test");
    removeLigament(def, "pACL", "test");
    LaxityRig defRig(prepareLaxitySpec(def, seedStudy().conditions, "test"));
    LoadCurve deficient = defRig.runLoadTest(LaxityTest::AnteriorPosterior, 30, o);
    ASSERT_TRUE(intact.ok) << intact.failure;
    ASSERT_TRUE(deficient.ok) << deficient.failure;
    EXPECT_GE(deficient.peakDisplacement(+1), 2.0 * intact.peakDisplacement(+1));
    // The ACL does not restrain posterior translation: "nearly unchanged" = 10 %
    // of the intact laxity, for the tibia's posterior limit (its position under
    // the peak posterior force). Measured from each knee's own neutral instead,
    // the posterior laxity also grows by the neutral's shift: the ACL is taut at
    // the intact knee's neutral (femur mesh revision 3, patellar tendon revision
    // 3), so without it the unloaded tibia rests 2.6 mm further anterior at 30 deg
    // while its posterior limit is the same to 1e-6 mm.
    EXPECT_NEAR(posteriorLimit_mm(deficient), posteriorLimit_mm(intact), 0.1 * std::abs(intact.peakDisplacement(-1)));
}

// The literature: sectioning the ACL leaves posterior laxity unchanged at every
// angle (Gollehon 1987; Grood 1988; Butler 1980). At every AP angle of the suite
// the change of the posterior translation from the intact knee's is within
// 0 +- 1 mm (laxity_literature.toml ap_posterior_acl_deficient_change), or a
// listed deviation. (The intact knee's own posterior laxity is held to its band
// by EveryPeakIsInItsLiteratureBandOrAKnownDeviation.)
TEST(LaxityProtocol, RemovingTheAclLeavesPosteriorLaxityUnchangedAtEveryAngle) {
    ModelSpec def = loadModelSpec(kKnee);
    removeLigament(def, "aACL", "test");
    removeLigament(def, "pACL", "test");
    LaxityRig defRig(prepareLaxitySpec(def, seedStudy().conditions, "test"));
    std::vector<BandCheck> checks;
    for (double a : seedStudy().angles_deg.at(LaxityTest::AnteriorPosterior)) {
        const LoadCurve& intact = intactCurve(LaxityTest::AnteriorPosterior, a);
        const LoadCurve deficient = defRig.runLoadTest(LaxityTest::AnteriorPosterior, a, seedOptions());
        ASSERT_TRUE(intact.ok && deficient.ok) << a << " deg: " << intact.failure << deficient.failure;
        // The posterior limit's change (see RemovingTheAclAtLeastDoublesAnteriorTranslationAt30).
        checks.push_back(checkAgainstBand(literature(), "ap_posterior_acl_deficient_change", a,
                                          posteriorLimit_mm(deficient) - posteriorLimit_mm(intact)));
        expectBandOrListed(checks.back());
    }
    std::printf("known_outside of this test (paste into %s):\n%s", literature().file.c_str(),
                knownOutsideToml(checks).c_str());
}

// Table 6: the ACL is the primary anterior restraint (literature: both bundles
// in extension, the anteromedial one in flexion), the PCL the primary posterior
// restraint at flexed angles (the seed's model: aPCL recruited with flexion;
// Chapter 4: "The PCL became taut at about 30 deg of knee flexion"). The project's
// target asks for ACL at 15-30 deg and PCL at 60 and 75 deg; the ACL is checked at all
// of the seed's AP angles and the PCL from 30 deg on (at 0-15 deg the seed's own
// model had the collateral/posterolateral structures first).
TEST(LaxityProtocol, CruciatesArePrimaryAnteroposteriorRestraints) {
    const auto bundles = intactRig().bundleNames();
    for (double a : seedStudy().angles_deg.at(LaxityTest::AnteriorPosterior)) {
        const LoadCurve& c = intactCurve(LaxityTest::AnteriorPosterior, a);
        ASSERT_TRUE(c.ok) << a << " deg: " << c.failure;
        EXPECT_TRUE(isAcl(c.primaryRestraint(+1, bundles))) << a << " deg: " << c.primaryRestraint(+1, bundles);
        if (a >= 30)
            EXPECT_TRUE(isPcl(c.primaryRestraint(-1, bundles))) << a << " deg: " << c.primaryRestraint(-1, bundles);
    }
}

// Every curve at every seed angle must converge (the seed reports all of them),
// rise monotonically with load, and stiffen with load: the first load step
// moves the tibia more than the last (the toe region of ligaments recruited
// from slack, Eqs 5-7). A curve may start without a toe region only where the
// knee is preloaded at its zero-load (neutral) equilibrium: some bundle already
// pulls in the load's direction there with at least 10 % of the peak load
// (N or N m), so the load first unloads that antagonist instead of recruiting
// slack fibres. (In this model: AP posterior at 75 deg, where ACL and PCL are
// both taut in flexion; varus/valgus at 0 and 75 deg, with the capsule, deep MCL
// and PCL taut at neutral.)
TEST(LaxityProtocol, LoadDisplacementCurvesAreMonotonicAndStiffen) {
    const LaxityOptions o = seedOptions();
    const auto bundles = intactRig().bundleNames();
    for (LaxityTest t : {LaxityTest::AnteriorPosterior, LaxityTest::InternalExternal, LaxityTest::VarusValgus})
        for (double angle : seedStudy().angles_deg.at(t)) {
            const std::string what = std::string(laxityTestName(t)) + " at " + std::to_string(int(angle)) + " deg";
            const LoadCurve& c = intactCurve(t, angle);
            ASSERT_TRUE(c.ok) << what << ": " << c.failure;
            ASSERT_EQ(c.steps.size(), 2u * o.loadSteps + 1);
            for (size_t i = 1; i < c.steps.size(); ++i)
                EXPECT_GT(c.steps[i].displacement, c.steps[i - 1].displacement) << what << ", step " << i;
            const size_t z = o.loadSteps, n = c.steps.size() - 1;
            ASSERT_EQ(c.steps[z].load, 0.0) << what;
            for (int dir : {+1, -1}) {
                const double first = dir > 0 ? c.steps[z + 1].displacement - c.steps[z].displacement
                                             : c.steps[z].displacement - c.steps[z - 1].displacement;
                const double last = dir > 0 ? c.steps[n].displacement - c.steps[n - 1].displacement
                                            : c.steps[1].displacement - c.steps[0].displacement;
                double preload = 0;  // largest bundle component along the load at zero load
                std::string who;
                for (size_t b = 0; b < bundles.size(); ++b)
                    if (dir * c.steps[z].bundleComponent[b] > preload) {
                        preload = dir * c.steps[z].bundleComponent[b];
                        who = bundles[b];
                    }
                EXPECT_TRUE(first > last || preload >= 0.1 * peakLoad(t))
                    << what << (dir > 0 ? " (+)" : " (-)") << ": no toe region (first step " << first << ", last "
                    << last << ") and no preload to explain it (largest: " << who << " " << preload << ")";
            }
        }
}

// Stated tolerance: 0.05 mm (AP) and 0.05 deg (IE, VV) at the peaks, for an
// equilibrium tolerance 500x tighter, a 10x smaller finite-difference step and
// a 4x smaller step limit, and for twice as many load steps (the path of
// quasi-static states must not depend on how finely it is followed).
TEST(LaxityProtocol, ResultsDoNotDependOnSolverSettings) {
    LaxityOptions coarse = seedOptions(), fine = seedOptions(), manySteps = seedOptions();
    fine.equilibrium.forceTolerance = 2e-5;
    fine.equilibrium.finiteDifferenceStep = 1e-8;
    fine.equilibrium.maxStep = 0.0005;
    coarse.equilibrium.forceTolerance = 2e-2;
    manySteps.loadSteps = 2 * seedOptions().loadSteps;
    for (LaxityTest t : {LaxityTest::AnteriorPosterior, LaxityTest::InternalExternal, LaxityTest::VarusValgus})
        for (double angle : {30.0, 75.0}) {
            if (t == LaxityTest::InternalExternal && angle > 60) continue;  // the seed's IE angles end at 60
            const std::string what = std::string(laxityTestName(t)) + " at " + std::to_string(int(angle)) + " deg";
            LoadCurve a = intactRig().runLoadTest(t, angle, coarse);
            LoadCurve b = intactRig().runLoadTest(t, angle, fine);
            LoadCurve m = intactRig().runLoadTest(t, angle, manySteps);
            ASSERT_TRUE(a.ok && b.ok && m.ok) << what << ": " << a.failure << b.failure << m.failure;
            for (int dir : {+1, -1}) {
                EXPECT_NEAR(a.peakDisplacement(dir), b.peakDisplacement(dir), 0.05) << what << " dir " << dir;
                EXPECT_NEAR(m.peakDisplacement(dir), b.peakDisplacement(dir), 0.05) << what << " dir " << dir;
            }
        }
}

// Plausibility against the literature the seed compares with (Figure 25: Markolf
// 1976 and 1981, Coobs 2007 and 2010, Griffith 2009, Tsai 2010, Anderson 2010,
// 5 N m about the tibial axis): the project reads that band as roughly 10-25 deg of
// rotation each way at 15-60 deg of flexion, and the seed calls its own model
// "slightly lax in axial rotation", partly from the missing menisci (removing
// them adds 2.4-4.6 deg, Markolf 1981, seed Chapter 3 Discussion). The figure's
// data points are not in the text, so the band is a range, not a target.
TEST(LaxityProtocol, AxialRotationLaxityAt30IsWithinTheLiteratureBand) {
    const LoadCurve& c = intactCurve(LaxityTest::InternalExternal, 30);
    ASSERT_TRUE(c.ok) << c.failure;
    const double internal = c.peakDisplacement(+1), external = -c.peakDisplacement(-1);
    EXPECT_GE(internal, 10.0);
    EXPECT_LE(internal, 25.0);
    EXPECT_GE(external, 10.0);
    EXPECT_LE(external, 25.0);
}

// Passive flexion 0-70 deg (Figure 15): the PCL must tighten with flexion. The
// seed: maximum strain 12 % in the posterior PCL bundle (Chapter 3 Results), the
// PCL taut from about 30 deg (Chapter 4 Discussion). Checked as physics: the
// largest strain of the run is a PCL bundle's, in its linear region (> 2 eps1 =
// 6 %, Eq 6) but below 20 % (beyond any ligament's physiological range); pPCL is
// slack at 15 deg and taut by 45 deg; no collateral or cruciate bundle goes more
// than 15 % slack (the old placement's failure: ACL, LCL and pMCL 22-36 % short).
TEST(LaxityProtocol, PassiveFlexionTightensThePcl) {
    const PassiveFlexionResult& r = passiveFlexion();
    ASSERT_TRUE(r.ok) << r.failure;
    EXPECT_TRUE(isPcl(r.maxStrainBundle)) << r.maxStrainBundle;
    EXPECT_GT(r.maxStrain, 0.06);
    EXPECT_LT(r.maxStrain, 0.20);
    const std::vector<double> flex = r.table.column("knee_flexion_deg");
    const std::vector<double> ppcl = r.table.column("pPCL_strain");
    // the loading half of the cycle (0 -> max)
    const size_t peak = size_t(std::max_element(flex.begin(), flex.end()) - flex.begin());
    auto at = [&](const std::vector<double>& col, double deg) {
        for (size_t i = 0; i <= peak; ++i)
            if (flex[i] >= deg) return col[i];
        return col[peak];
    };
    EXPECT_LT(at(ppcl, 15), 0.0);
    EXPECT_GT(at(ppcl, 45), 0.0);
    for (const char* b : {"aACL", "pACL", "aMCL", "pMCL", "LCL"}) {
        const std::vector<double> e = r.table.column(std::string(b) + "_strain");
        for (size_t i = 0; i <= peak; ++i) EXPECT_GT(e[i], -0.15) << b << " at " << flex[i] << " deg";
    }
}

// The seed (Chapter 3 Results): the largest passive strain is the posterior
// PCL bundle's, 12 % (band 12 +- 3 %, laxity_literature.toml).
TEST(LaxityProtocol, PassiveMaximumStrainIsThePosteriorPclsNearTheSeeds12Percent) {
    const PassiveFlexionResult& r = passiveFlexion();
    ASSERT_TRUE(r.ok) << r.failure;
    EXPECT_EQ(r.maxStrainBundle, "pPCL");
    const BandCheck c =
        checkAgainstBand(literature(), "passive_max_strain", seedOptions().passiveMaxFlexion_deg, r.maxStrain);
    expectBandOrListed(c);
    std::printf("known_outside of this test (paste into %s):\n%s", literature().file.c_str(),
                knownOutsideToml({c}).c_str());
}

TEST(LaxityProtocol, BadInputIsNamed) {
    EXPECT_THROW(parseLaxityTest("lachman", "--tests"), InputError);
    const std::string out = std::string(KNEESIM_TEST_TMP_DIR) + "/laxity_bad";
    std::filesystem::create_directories(std::string(KNEESIM_TEST_TMP_DIR));
    auto run = [&](const std::string& args) {  // an argument vector, no shell
        std::vector<std::string> argv = {"--no-plots", "--out", out};
        std::istringstream in(args);
        for (std::string a; in >> a;) argv.push_back(a);
        return test::runProgram("kneesim-laxity", argv, std::string(KNEESIM_TEST_TMP_DIR) + "/laxity_bad.log").exitCode;
    };
    EXPECT_EQ(run("--tests lachman"), 2);
    EXPECT_EQ(run("--tests ap --angles 150"), 2);
    EXPECT_EQ(run("--tests ap --angles 30 --remove ACL"), 2);
    EXPECT_EQ(run("--tests ap --angles 30 --set LCL.colour=3"), 2);
    EXPECT_EQ(run("--tests ap --angles 30 --model /nonexistent.toml"), 2);
    EXPECT_EQ(run("--tests ap --angles 30"), 0);
}
