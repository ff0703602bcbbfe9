// Tests of the quasi-static passive flexion path and of the roughness measure it
// is judged by (the target: no sample-to-sample wiggle above 0.05 mm /
// 0.05 deg in the secondary kinematics sampled every 0.5 deg from 0 to 90 deg).
#include "kneesim/CartilageContact.h"
#include "kneesim/InputError.h"
#include "kneesim/KneeModel.h"
#include "kneesim/LaxityProtocol.h"
#include "kneesim/LaxityStudy.h"
#include "kneesim/LigamentSet.h"
#include "kneesim/ModelFile.h"
#include "kneesim/PassivePathRoughness.h"
#include "kneesim/QuasiStaticPassiveFlexion.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

using namespace kneesim;

namespace {
const std::string kStudyFile = std::string(KNEESIM_MODEL_DIR) + "/studies/laxity.toml";

// The seed's conditions and solver options (the study file), with the path's
// maximum and step as a test asks.
const LaxityStudy& seedStudy() {
    static const LaxityStudy study = loadLaxityStudy(kStudyFile);
    return study;
}
LaxityOptions pathOptions(double max_deg, double step_deg) {
    LaxityOptions o = seedStudy().options;
    o.passiveMaxFlexion_deg = max_deg;
    o.passiveStep_deg = step_deg;
    return o;
}
const LaxityRig& intactRig() {
    static const LaxityRig rig(prepareLaxitySpec(loadModelSpec(seedStudy().modelFile), seedStudy().conditions, "test"));
    return rig;
}
// The path 0-90 deg every 0.5 deg, solved once for the tests that read it.
const PassiveFlexionResult& path0to90() {
    static const PassiveFlexionResult r = runQuasiStaticPassiveFlexion(intactRig(), pathOptions(90.0, 0.5));
    return r;
}
std::string readFile(const std::string& path) {
    std::ifstream f(path);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
}
}  // namespace

// A quadratic is its own trend: residual zero (to rounding) everywhere,
// including the shifted windows at both ends.
TEST(PassivePathRoughness, QuadraticHasNoResidual) {
    std::vector<double> y;
    for (int i = 0; i < 40; ++i) y.push_back(3.0 - 0.7 * i + 0.05 * i * i);
    const Roughness r = measureRoughness(y, 5);
    EXPECT_LT(r.maxResidual, 1e-12);
}

// A sample-to-sample wiggle a (-1)^i on a linear trend: the 11-point quadratic
// Savitzky-Golay smoother (published coefficients -36, 9, 44, 69, 84, 89, 84,
// 69, 44, 9, -36 over 429; Savitzky & Golay 1964, Table I) passes the
// alternating sequence with gain 61/429 and the trend exactly, so every sample
// with a centred window keeps a residual of a (1 - 61/429) = a 368/429.
TEST(PassivePathRoughness, AlternatingWiggleKeepsTheSavitzkyGolayResidual) {
    const double a = 0.1;
    std::vector<double> y;
    for (int i = 0; i < 60; ++i) y.push_back(2.0 + 0.3 * i + a * (i % 2 ? -1 : 1));
    const std::vector<double> r = trendResiduals(y, 5);
    for (int i = 5; i < 55; ++i) EXPECT_NEAR(r[i], a * (i % 2 ? -1 : 1) * 368.0 / 429.0, 1e-12) << i;
    EXPECT_GE(measureRoughness(y, 5).maxResidual, a * 368.0 / 429.0 - 1e-12);
}

TEST(PassivePathRoughness, RejectsTooFewSamples) {
    EXPECT_THROW(measureRoughness(std::vector<double>(10, 0.0), 5), std::invalid_argument);
    EXPECT_THROW(measureRoughness(std::vector<double>(10, 0.0), 1), std::invalid_argument);
}

// The passive flexion path 0-90 deg every 0.5 deg, as equilibria. Each
// secondary coordinate's residual from its local quadratic trend over 7 samples
// (3 deg) stays below 0.05 deg / 0.05 mm. The 7-sample window: the path has one
// real, sharp feature, the cruciate handover at 18.5-20.5 deg (the aACL goes
// slack at 18.5 deg, the pPCL becomes taut at 20.5; between them no cruciate
// holds the tibia and the anterior translation falls 0.15 mm per 0.5 deg instead
// of 0.01), which an 11-sample (5 deg) quadratic cannot follow (residual 0.058 deg,
// 0.056 mm there, under 0.01 elsewhere); a sample-to-sample wiggle is seen by
// either window (the test above). The forward sweep of runPassiveFlexion (2 s
// to 90 deg, undamped free coordinates) measures up to 0.16 deg and 0.094 mm by
// the same rule (kneesim-passive-path --dynamic), and lags the equilibrium path
// by up to 4.1 deg of internal rotation and 1.4 mm anterior translation.
TEST(QuasiStaticPassiveFlexion, SecondaryKinematicsSmoothEveryHalfDegreeTo90) {
    const PassiveFlexionResult& r = path0to90();
    ASSERT_TRUE(r.ok) << r.failure;
    const std::vector<double> flex = r.table.column("knee_flexion_deg");
    ASSERT_EQ(flex.size(), 181u);
    for (size_t i = 0; i < flex.size(); ++i) ASSERT_NEAR(flex[i], 0.5 * i, 1e-9);  // flexion is prescribed
    for (const char* c : {"knee_adduction_deg", "knee_internal_rotation_deg", "knee_tx_mm", "knee_ty_mm", "knee_tz_mm",
                          "patella_ty_mm"}) {
        const Roughness g = measureRoughness(r.table.column(c), 3);
        EXPECT_LT(g.maxResidual, 0.05) << c << " at " << 0.5 * g.atSample << " deg";
    }
}

// Tibial internal rotation along the passive path, relative to full extension,
// at every 10 deg from 10 to 90 deg, against two cadaver passive-flexion studies:
//  - Wilson, Feikes, Zavatsky & O'Connor 2000 (J Biomech 33:465), 15 knees:
//    every specimen rotated internally as it was flexed: rotation > 0;
//  - Most, Axe & Li 2004 (J Biomech 37:1743), 6 knees: at 90 deg 13.8 +/- 10.2
//    deg about the geometric centre axis (4.8 +/- 9.4 about the epicondylar
//    axis): mean +/- SD [3.6, 24.0] deg at 90 deg, and no smaller angle beyond
//    its upper end (in both studies the rotation grows with flexion).
// The model's flexion axis (the femur frame's z, seed Chapter 3) is neither of
// Most's axes, and the axis alone moves their 90 deg value by 9 deg, so the
// upper end is the higher (GCA) band's; the lower end at 90 deg is the GCA
// band's too, with Wilson's sign at every angle. Before femur mesh revision 3
// (FEMUR_MESH.md) the model exceeded the upper end from 50 deg on.
TEST(QuasiStaticPassiveFlexion, InternalRotationWithinCadaverBandsEvery10Deg) {
    const PassiveFlexionResult& r = path0to90();
    ASSERT_TRUE(r.ok) << r.failure;
    const std::vector<double> ir = r.table.column("knee_internal_rotation_deg");
    ASSERT_EQ(ir.size(), 181u);
    const double mostUpper_deg = 13.8 + 10.2, mostLower_deg = 13.8 - 10.2;
    for (int a = 10; a <= 90; a += 10) {
        const double rel_deg = ir[2 * a] - ir[0];
        EXPECT_GT(rel_deg, 0.0) << "external rotation at " << a << " deg (Wilson 2000: internal)";
        EXPECT_LE(rel_deg, mostUpper_deg) << a << " deg";
    }
    EXPECT_GE(ir[180] - ir[0], mostLower_deg) << "90 deg (Most 2004)";
}

// Medial-lateral translation of the centre of the tibial plateau (midway between
// the two plateau rectangles' centres), in the femur frame, relative to full
// extension (the tibia origin used to drift 14 mm medially):
//  - Belvedere, Leardini et al. 2011 (J Biomech 44:877), 22 knees in passive
//    motion: in the femoral frame the centre of the tibial plateau moved
//    4.8 +/- 2.8 mm medially over the flexion arc: no excursion beyond 7.6 mm
//    (mean + SD) at any 10 deg step from 0 to 90 deg, nor over the whole path;
//  - Wilson et al. 2000: a tibial reference point moved medially with flexion,
//    and so does Belvedere's mean: medial at 90 deg.
// The point matters: the tibia origin (knee_tz_mm) lies 20 mm above and 11 mm in
// front of the plateau centre, so internal rotation and adduction carry it
// further. Before femur mesh revision 3 the origin moved 11.8 mm medially by 90
// deg (the "13 mm" of the report that led to it) but the plateau centre only 3.6 mm; now 6.7 and 3.8 mm.
TEST(QuasiStaticPassiveFlexion, MedialLateralTranslationWithinCadaverBandsEvery10Deg) {
    const PassiveFlexionResult& r = path0to90();
    ASSERT_TRUE(r.ok) << r.failure;
    const CartilageContact* contact = intactRig().model().contact();
    ASSERT_TRUE(contact);
    ASSERT_EQ(contact->getNumPlanes(), 2);
    const SimTK::Vec3 p_T = 0.5 * (contact->getPlane(0).origin_T + contact->getPlane(1).origin_T);
    const auto col = [&](const char* c) { return r.table.column(c); };
    const std::vector<double> fl = col("knee_flexion_deg"), ad = col("knee_adduction_deg"),
                              ie = col("knee_internal_rotation_deg"), tz = col("knee_tz_mm");
    const double d = SimTK::Pi / 180;
    // Plateau centre in the femur frame: t + R_FT p_T, R_FT the joint's body-fixed
    // 3-1-2 sequence (TibiofemoralJoint.h: -flexion about z, adduction about x,
    // internal rotation about y).
    const auto z_F_mm = [&](size_t i) {
        const SimTK::Rotation R = SimTK::Rotation(-fl[i] * d, SimTK::ZAxis) * SimTK::Rotation(ad[i] * d, SimTK::XAxis) *
                                  SimTK::Rotation(ie[i] * d, SimTK::YAxis);
        return tz[i] + 1000 * (R * p_T)[2];
    };
    const double belvedereMaxExcursion_mm = 4.8 + 2.8;
    double lo = 0, hi = 0;
    for (int a = 10; a <= 90; a += 10) {
        const double dz_mm = z_F_mm(2 * a) - z_F_mm(0);
        EXPECT_LE(std::abs(dz_mm), belvedereMaxExcursion_mm) << a << " deg";
        lo = std::min(lo, dz_mm);
        hi = std::max(hi, dz_mm);
    }
    EXPECT_LE(hi - lo, belvedereMaxExcursion_mm) << "ML excursion over 0-90 deg";
    EXPECT_LT(z_F_mm(180) - z_F_mm(0), 0.0) << "90 deg: lateral, not medial (Wilson 2000, Belvedere 2011)";
}

// The largest ligament strain over the seed's passive flexion (0-70 deg, the
// study file's range) is in the posterior bundle of the PCL and near the seed's
// 12 % (Chapter 3, "Passive Flexion/Extension Test": "12% in the posterior bundle
// of the PCL"): within 3 percentage points (a quarter of it).
TEST(QuasiStaticPassiveFlexion, LargestPassiveStrainIsInPPCLNearTheSeeds12Percent) {
    const PassiveFlexionResult r = runQuasiStaticPassiveFlexion(intactRig(), seedStudy().options);
    ASSERT_TRUE(r.ok) << r.failure;
    EXPECT_EQ(r.maxStrainBundle, "pPCL");
    EXPECT_NEAR(r.maxStrain, 0.12, 0.03) << "at " << r.maxStrainFlexion_deg << " deg";
}

// The laxity suite's default maximum (70 deg) need not be a multiple of the step.
TEST(QuasiStaticPassiveFlexion, EndsAtTheMaximumOffTheGrid) {
    const PassiveFlexionResult r = runQuasiStaticPassiveFlexion(intactRig(), pathOptions(10.3, 0.5));
    ASSERT_TRUE(r.ok) << r.failure;
    const std::vector<double> flex = r.table.column("knee_flexion_deg");
    ASSERT_EQ(flex.size(), 22u);  // 0, 0.5, ..., 10, 10.3
    EXPECT_NEAR(flex[20], 10.0, 1e-9);
    EXPECT_NEAR(flex.back(), 10.3, 1e-9);
}

TEST(QuasiStaticPassiveFlexion, RejectsBadPath) {
    EXPECT_THROW(runQuasiStaticPassiveFlexion(intactRig(), pathOptions(90.0, 0.0)), std::invalid_argument);
    EXPECT_THROW(runQuasiStaticPassiveFlexion(intactRig(), pathOptions(150.0, 0.5)), std::invalid_argument);
}

// The tracked ACL point is the study's (the most posterior tibial attachment of
// its tracked bundles), and it starts where the path starts.
TEST(QuasiStaticPassiveFlexion, TracksTheStudysAttachment) {
    LaxityOptions o = pathOptions(2.0, 0.5);
    const PassiveFlexionResult r = runQuasiStaticPassiveFlexion(intactRig(), o);
    ASSERT_TRUE(r.ok) << r.failure;
    EXPECT_EQ(r.aclPointBundle,
              intactRig()
                  .model()
                  .ligaments()
                  ->getBundle(trackedAttachmentBundle(intactRig().model().ligaments(), o.passiveTrackedBundles))
                  .name);
    EXPECT_NE(std::find(o.passiveTrackedBundles.begin(), o.passiveTrackedBundles.end(), r.aclPointBundle),
              o.passiveTrackedBundles.end());
    EXPECT_EQ(r.table.column("acl_tibial_point_dx_mm")[0], 0.0);
    o.passiveTrackedBundles = {};  // an ACL-deficient knee tracks none
    const PassiveFlexionResult none = runQuasiStaticPassiveFlexion(intactRig(), o);
    ASSERT_TRUE(none.ok) << none.failure;
    EXPECT_EQ(none.aclPointBundle, "");
}

// A stop request seen before an angle ends the path there, flagged, keeping
// nothing half-solved.
TEST(QuasiStaticPassiveFlexion, AStopRequestEndsThePath) {
    std::atomic<bool> stop{true};
    const PassiveFlexionResult r = runQuasiStaticPassiveFlexion(intactRig(), pathOptions(10.0, 0.5), StopToken(&stop));
    EXPECT_TRUE(r.interrupted);
    EXPECT_FALSE(r.ok);
    EXPECT_EQ(r.table.numRows(), 0u);
}

// The study file chooses the path: its `path` key is honoured by
// runLaxityStudy, and anything but the two documented values is refused by
// file and key.
TEST(QuasiStaticPassiveFlexion, TheStudyFileChoosesThePath) {
    EXPECT_EQ(seedStudy().options.passivePath, LaxityOptions::PassivePath::QuasiStatic);
    LaxityStudy st = seedStudy();
    st.tests = {LaxityTest::Passive};
    st.options.passiveMaxFlexion_deg = 3.0;
    const LaxitySuiteResults q = runLaxityStudy(st);
    ASSERT_TRUE(q.passive.ok) << q.passive.failure;
    EXPECT_EQ(q.passive.table.numRows(), 7u);  // 0, 0.5, ..., 3 deg
    st.options.passivePath = LaxityOptions::PassivePath::Dynamic;
    st.options.passiveHalfCycle_s = 0.1;
    const LaxitySuiteResults d = runLaxityStudy(st);
    ASSERT_TRUE(d.passive.ok) << d.passive.failure;
    EXPECT_NEAR(d.passive.table.column("knee_flexion_deg").back(), 0.0, 1e-6);  // the sweep comes back to 0

    const std::string text = readFile(kStudyFile);
    const std::string key = "\npath = \"quasi_static\"";  // the key, not the comment above it
    ASSERT_NE(text.find(key), std::string::npos);
    const std::string dir = std::string(KNEESIM_TEST_TMP_DIR) + "/passive_path";
    std::filesystem::create_directories(dir);
    for (const auto& [value, good] :
         std::vector<std::pair<std::string, bool>>{{"\"dynamic\"", true}, {"\"wiggly\"", false}}) {
        std::string t = text;
        t.replace(t.find(key), key.size(), "\npath = " + value);
        const std::string file = dir + "/laxity.toml";
        std::ofstream(file) << t;
        if (good) {
            EXPECT_EQ(loadLaxityStudy(file).options.passivePath, LaxityOptions::PassivePath::Dynamic);
            continue;
        }
        try {
            loadLaxityStudy(file);
            ADD_FAILURE() << "accepted path = " << value;
        } catch (const InputError& e) {
            const std::string msg = e.what();
            EXPECT_NE(msg.find(file), std::string::npos) << msg;
            EXPECT_NE(msg.find("path"), std::string::npos) << msg;
            EXPECT_NE(msg.find("quasi_static"), std::string::npos) << msg;
        }
    }
}
