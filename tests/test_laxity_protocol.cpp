// The Chapter 3 laxity protocols as physics: ACL deficiency, primary restraints,
// load-displacement shape, solver-setting independence, and bad input.
#include "kneesim/InputError.h"
#include "kneesim/LaxityProtocol.h"
#include "kneesim/ModelFile.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <memory>

using namespace kneesim;

namespace {

const std::string kKnee = std::string(KNEESIM_MODEL_DIR) + "/knee/knee.toml";

LaxityRig& intactRig() {
    static LaxityRig rig(prepareLaxitySpec(loadModelSpec(kKnee)));
    return rig;
}

bool isAcl(const std::string& b) { return b == "aACL" || b == "pACL"; }
bool isPcl(const std::string& b) { return b == "aPCL" || b == "pPCL"; }

}  // namespace

TEST(LaxityProtocol, RemovingTheAclAtLeastDoublesAnteriorTranslationAt30) {
    LaxityOptions o;
    LoadCurve intact = intactRig().runLoadTest(LaxityTest::AnteriorPosterior, 30, o);
    ModelSpec def = loadModelSpec(kKnee);
    removeLigament(def, "aACL", "test");
    removeLigament(def, "pACL", "test");
    LaxityRig defRig(prepareLaxitySpec(def));
    LoadCurve deficient = defRig.runLoadTest(LaxityTest::AnteriorPosterior, 30, o);
    ASSERT_TRUE(intact.ok) << intact.failure;
    ASSERT_TRUE(deficient.ok) << deficient.failure;
    EXPECT_GE(deficient.peakDisplacement(+1), 2.0 * intact.peakDisplacement(+1));
    EXPECT_NEAR(deficient.peakDisplacement(-1), intact.peakDisplacement(-1),
                0.1 * std::abs(intact.peakDisplacement(-1)));
}

TEST(LaxityProtocol, CruciatesArePrimaryAnteroposteriorRestraints) {
    LaxityOptions o;
    const auto bundles = intactRig().bundleNames();
    for (double a : {15.0, 30.0}) {
        LoadCurve c = intactRig().runLoadTest(LaxityTest::AnteriorPosterior, a, o);
        ASSERT_TRUE(c.ok) << c.failure;
        EXPECT_TRUE(isAcl(c.primaryRestraint(+1, bundles))) << a << " deg: " << c.primaryRestraint(+1, bundles);
    }
    for (double a : {45.0, 60.0}) {
        LoadCurve c = intactRig().runLoadTest(LaxityTest::AnteriorPosterior, a, o);
        ASSERT_TRUE(c.ok) << c.failure;
        EXPECT_TRUE(isPcl(c.primaryRestraint(-1, bundles))) << a << " deg: " << c.primaryRestraint(-1, bundles);
    }
}

TEST(LaxityProtocol, LoadDisplacementCurvesAreMonotonicAndStiffen) {
    LaxityOptions o;
    for (LaxityTest t : {LaxityTest::AnteriorPosterior, LaxityTest::InternalExternal, LaxityTest::VarusValgus})
    for (double angle : {15.0, 45.0}) {
        LoadCurve c = intactRig().runLoadTest(t, angle, o);
        ASSERT_TRUE(c.ok) << laxityTestName(t) << ": " << c.failure;
        ASSERT_EQ(c.steps.size(), 2u * o.loadSteps + 1);
        for (size_t i = 1; i < c.steps.size(); ++i)
            EXPECT_GT(c.steps[i].displacement, c.steps[i - 1].displacement) << laxityTestName(t) << " " << angle << " deg, step " << i;
        // Toe region: the first load step moves the tibia more than the last.
        const size_t z = o.loadSteps, n = c.steps.size() - 1;
        double firstPos = c.steps[z + 1].displacement - c.steps[z].displacement;
        double lastPos = c.steps[n].displacement - c.steps[n - 1].displacement;
        double firstNeg = c.steps[z].displacement - c.steps[z - 1].displacement;
        double lastNeg = c.steps[1].displacement - c.steps[0].displacement;
        EXPECT_GT(firstPos, lastPos) << laxityTestName(t);
        EXPECT_GT(firstNeg, lastNeg) << laxityTestName(t);
    }
}

TEST(LaxityProtocol, ResultsDoNotDependOnSolverSettings) {
    LaxityOptions coarse, fine;
    fine.equilibrium.forceTolerance = 1e-5;
    fine.equilibrium.finiteDifferenceStep = 1e-8;
    fine.equilibrium.maxStep = 0.0005;
    coarse.equilibrium.forceTolerance = 2e-2;
    LoadCurve a = intactRig().runLoadTest(LaxityTest::AnteriorPosterior, 30, coarse);
    LoadCurve b = intactRig().runLoadTest(LaxityTest::AnteriorPosterior, 30, fine);
    ASSERT_TRUE(a.ok && b.ok) << a.failure << b.failure;
    // Stated tolerance: 0.05 mm at the peaks.
    EXPECT_NEAR(a.peakDisplacement(+1), b.peakDisplacement(+1), 0.05);
    EXPECT_NEAR(a.peakDisplacement(-1), b.peakDisplacement(-1), 0.05);
}

TEST(LaxityProtocol, BadInputIsNamed) {
    EXPECT_THROW(parseLaxityTest("lachman", "--tests"), InputError);
    const std::string exe = std::string(KNEESIM_SCENARIO_DIR) + "/kneesim-laxity";
    const std::string out = std::string(KNEESIM_TEST_TMP_DIR) + "/laxity_bad";
    auto run = [&](const std::string& args) {
        int rc = std::system((exe + " --no-plots --out " + out + " " + args + " > /dev/null 2>&1").c_str());
        return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
    };
    EXPECT_EQ(run("--tests lachman"), 2);
    EXPECT_EQ(run("--tests ap --angles 150"), 2);
    EXPECT_EQ(run("--tests ap --angles 30 --remove ACL"), 2);
    EXPECT_EQ(run("--tests ap --angles 30 --set LCL.colour=3"), 2);
    EXPECT_EQ(run("--tests ap --angles 30 --model /nonexistent.toml"), 2);
    EXPECT_EQ(run("--tests ap --angles 30"), 0);
}
