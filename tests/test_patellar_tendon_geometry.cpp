// Tests of the patellar tendon: its geometry readout (PatellarTendonGeometry.h),
// its lengths against the seed's Table 4 once Table 2's patellar points are read
// in the seed's patella frame (models/knee/PATELLAR_PATH.md, "Table 2 / Table 4
// conflict"), the patella's height (Insall-Salvati ratio), and the sagittal
// tendon angle along the passive flexion path against published measurements
// (the tendon's revision 3, models/knee/PATELLAR_PATH.md).
#include "kneesim/KneeModel.h"
#include "kneesim/LaxityProtocol.h"
#include "kneesim/LaxityStudy.h"
#include "kneesim/LigamentSet.h"
#include "kneesim/ModelFile.h"
#include "kneesim/PatellarTendonGeometry.h"
#include "kneesim/PatellofemoralJoint.h"
#include "kneesim/QuasiStaticPassiveFlexion.h"
#include "kneesim/TibiofemoralJoint.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

using namespace kneesim;

namespace {
constexpr double kPi = 3.14159265358979323846;
const std::string kKneeFile = std::string(KNEESIM_MODEL_DIR) + "/knee/knee.toml";
const std::string kStudyFile = std::string(KNEESIM_MODEL_DIR) + "/studies/laxity.toml";

const KneeModel& knee() {
    static const KneeModel model(loadModelSpec(kKneeFile));
    return model;
}

const LigamentSpec& bundleSpec(const std::string& name) {
    const LigamentSpec* l = knee().spec().findLigament(name);
    if (!l) throw std::runtime_error("knee.toml has no bundle " + name);
    return *l;
}
}  // namespace

// The readout against a hand computation from the data alone: at the reference
// configuration the femur, tibia and patella frames are aligned (seed Chapter
// 3), so the tendon vector is (patella origin + patellar point) - (tibia origin
// + tibial point), the patella origin being the path's full-extension row and
// the tibia origin the joint's default translation (knee.toml).
TEST(PatellarTendonGeometry, MatchesTheDataAtTheReferenceConfiguration) {
    const KneeModel& m = knee();
    const int b = centralPatellarTendonBundle(m);
    ASSERT_GE(b, 0);
    EXPECT_EQ(m.ligaments()->getBundle(b).name, m.patellarTendonBundles().front());
    const SimTK::State s = m.initialState();
    const PatellarTendonGeometry g = patellarTendonGeometry(m, b, s);

    const JointSpec* pf = nullptr;
    const JointSpec* tf = nullptr;
    for (const JointSpec& j : m.spec().joints) {
        if (j.type == "patellofemoral_path") pf = &j;
        if (j.type == "tibiofemoral_6dof") tf = &j;
    }
    ASSERT_TRUE(pf && tf);
    const PatellarPath path = loadPatellarPath(pf->pathFile);
    const auto row = std::find_if(path.ty_m.begin(), path.ty_m.end(),
                                  [&](double y) { return std::abs(y - pf->defaultPathCoordinate_m) < 1e-12; });
    ASSERT_NE(row, path.ty_m.end()) << "the path has a row at full extension";
    const size_t k = size_t(row - path.ty_m.begin());
    ASSERT_NEAR(path.rz_rad[k], 0.0, 1e-12);  // aligned at extension
    const LigamentSpec& t = bundleSpec(m.patellarTendonBundles().front());
    const bool originOnPatella = t.origin.body == m.patellaBodyName();
    const SimTK::Vec3 pPatella = originOnPatella ? t.origin.point_m : t.insertion.point_m;
    const SimTK::Vec3 pTibia = originOnPatella ? t.insertion.point_m : t.origin.point_m;
    const SimTK::Vec3 d = (SimTK::Vec3(path.tx_m[k], path.ty_m[k], 0) + pPatella) - (tf->defaultTranslation_m + pTibia);
    EXPECT_NEAR(g.length_m, d.norm(), 1e-12);
    EXPECT_NEAR(g.sagittalAngle_rad, std::atan2(d[0], d[1]), 1e-12);
    // no bundle (a removed tendon: centralPatellarTendonBundle gives -1) or
    // an index past the end is refused, not measured
    EXPECT_THROW(patellarTendonGeometry(m, -1, s), std::invalid_argument);
    EXPECT_THROW(patellarTendonGeometry(m, m.ligaments()->getNumBundles(), s), std::invalid_argument);
}

// Flexing the knee about the femur z axis through the tendon's tibial end, the
// patella held: the tendon is the same segment in space (its length unchanged),
// and the tibia's long axis has turned anteriorly by the flexion, so the angle
// measured from it falls by exactly the flexion.
TEST(PatellarTendonGeometry, AngleTurnsWithTheTibiaAboutTheTendonsTibialEnd) {
    const KneeModel& m = knee();
    const int b = centralPatellarTendonBundle(m);
    SimTK::State s = m.initialState();
    const PatellarTendonGeometry g0 = patellarTendonGeometry(m, b, s);
    const LigamentSpec& t = bundleSpec(m.patellarTendonBundles().front());
    const SimTK::Vec3 pTibia = t.origin.body == m.tibiaBodyName() ? t.origin.point_m : t.insertion.point_m;
    TibiofemoralCoordinates c = TibiofemoralJoint::getCoordinates(s, m.tibiofemoral());
    const SimTK::Vec3 end_F = c.translation_m + pTibia;  // frames aligned at the reference
    for (double flex_deg : {10.0, 30.0, 60.0}) {
        TibiofemoralCoordinates f = c;
        f.flexion_rad = flex_deg * kPi / 180;
        // keep the tendon's tibial end where it was: origin = end - R(-flex) p
        const SimTK::Rotation R(-f.flexion_rad, SimTK::ZAxis);
        f.translation_m = end_F - R * pTibia;
        TibiofemoralJoint::setCoordinates(s, m.tibiofemoral(), f);
        m.system().realize(s, SimTK::Stage::Position);
        const PatellarTendonGeometry g = patellarTendonGeometry(m, b, s);
        EXPECT_NEAR(g.length_m, g0.length_m, 1e-12) << flex_deg;
        EXPECT_NEAR(g.sagittalAngle_rad, g0.sagittalAngle_rad - f.flexion_rad, 1e-12) << flex_deg;
    }
}

// Table 4 (seed Chapter 3): reference (= full-extension) lengths of the three
// tendon bundles 48, 52 and 51 mm. Within 10 %. As Table 2 prints the
// patellar points (in the source model's apex frame), they were 97.7, 102.3 and
// 101.4 mm: the patella and the tendon in series.
TEST(PatellarTendon, BundleLengthsAtExtensionMatchTable4) {
    const KneeModel& m = knee();
    const SimTK::State s = m.initialState();
    const std::vector<std::pair<std::string, double>> table4{
        {"patlig", 0.048}, {"Med_patlig", 0.052}, {"Lat_patlig", 0.051}};
    ASSERT_EQ(m.patellarTendonBundles().size(), table4.size());
    for (const auto& [name, l4] : table4) {
        const int i = m.ligaments()->findBundle(name);
        ASSERT_GE(i, 0) << name;
        const double l = m.ligaments()->getLength(s, i);
        EXPECT_NEAR(l, l4, 0.10 * l4) << name << " " << 1000 * l << " mm";
    }
}

// Patellar height (Insall & Salvati 1971, Radiology 101:101-104): tendon length
// over the patella's length, normal 1.0 (0.8-1.2). The patella's length is its
// proximal pole (the frame origin) to its apex (the tendon's patellar
// attachment) in the patella frame.
TEST(PatellarTendon, InsallSalvatiRatioIsNormal) {
    const KneeModel& m = knee();
    const SimTK::State s = m.initialState();
    const int b = centralPatellarTendonBundle(m);
    const LigamentSpec& t = bundleSpec(m.patellarTendonBundles().front());
    const SimTK::Vec3 apex_P = t.origin.body == m.patellaBodyName() ? t.origin.point_m : t.insertion.point_m;
    const double ratio = m.ligaments()->getLength(s, b) / apex_P.norm();
    EXPECT_GE(ratio, 0.8);
    EXPECT_LE(ratio, 1.2);
}

// The sagittal patellar tendon angle (tibia frame, + = the tendon pulls the
// tibia anteriorly) along the model's quasi-static passive flexion path, every
// 15 deg from 0 to maxFlexion_deg. Band: about +20 deg at full extension falling
// about linearly to about 0 deg at 90 deg, held as +-5 deg around 20 - 20 theta/90
// (+15..+25 deg at 0, -5..+5 at 90): van Eijden et al. 1986 (J Biomech 19:219,
// cadaver), Nisell et al. 1986 (Acta Orthop Scand 57:41, radiographs) and Buff et
// al. 1988 (J Biomech 21:17, cadaver), as reviewed by Tsaopoulos et al. 2006
// (Clin Biomech 21:657). Under load (single-leg lunge, dual fluoroscopy) DeFrate
// et al. 2007 (J Biomech 40:1716) find the tendon anterior below 60 deg and
// posterior beyond, the same fall. The angle must also fall with flexion.
namespace {
void expectSagittalAngleInBand(int maxFlexion_deg) {
    const LaxityStudy study = loadLaxityStudy(kStudyFile);
    const LaxityRig rig(prepareLaxitySpec(loadModelSpec(study.modelFile), study.conditions, "test"));
    LaxityOptions o = study.options;
    o.passiveMaxFlexion_deg = maxFlexion_deg;
    o.passiveStep_deg = 1.0;
    const PassiveFlexionResult r = runQuasiStaticPassiveFlexion(rig, o);
    ASSERT_TRUE(r.ok) << r.failure;
    const std::vector<double> flex = r.table.column("knee_flexion_deg");
    const std::vector<double> angle = r.table.column("patellar_tendon_angle_deg");
    const std::vector<double> length = r.table.column("patellar_tendon_length_mm");
    const std::vector<double> rotation = r.table.column("knee_internal_rotation_deg");
    double previous = 1e9;
    for (int theta = 0; theta <= maxFlexion_deg; theta += 15) {
        const auto it = std::find_if(flex.begin(), flex.end(), [&](double f) { return std::abs(f - theta) < 1e-9; });
        ASSERT_NE(it, flex.end()) << theta;
        const size_t i = size_t(it - flex.begin());
        const double centre = 20.0 - 20.0 * theta / 90.0;
        const std::string where = "at " + std::to_string(theta) + " deg (tendon " + std::to_string(length[i]) +
                                  " mm, tibial internal rotation " + std::to_string(rotation[i]) + " deg)";
        EXPECT_GE(angle[i], centre - 5.0) << where;
        EXPECT_LE(angle[i], centre + 5.0) << where;
        EXPECT_LT(angle[i], previous) << "the angle falls with flexion, " << where;
        previous = angle[i];
    }
    EXPECT_GT(angle.front(), 0.0) << "pulls the tibia anteriorly at full extension";
}
}  // namespace

TEST(PatellarTendon, SagittalAngleAlongThePassivePathIsInThePublishedBandTo45Deg) {
    expectSagittalAngleInBand(45);
}

// The same to 90 deg (every 15 deg). Before femur mesh revision 3
// the tibia rotated 32-37 deg internally by 60-90 deg, which turned the
// tendon out of the tibia's sagittal plane (-4, -10, -10 deg at 60, 75, 90 deg);
// with the revision-3 knee's 19-22 deg it is in band.
TEST(PatellarTendon, SagittalAngleAlongThePassivePathIsInThePublishedBandTo90Deg) {
    expectSagittalAngleInBand(90);
}
