// The patellar tendon moment arm of the unloaded knee (seed Eq 8: the distance
// from the tendon's line of action to the tibiofemoral FHA of a 5 deg step)
// along the quasi-static passive flexion path, against published measurements
// made the same way (the decomposition is in
// docs/investigations/loading_anterior_shift.md, "The extensor lever").
//
// Sources, all with the arm about a helical (screw) axis of the tibia in the femur:
//   - Krevolin, Pandy & Pearce 2004 (J Biomech 37:785, six cadaver knees, the
//     finite screw axis): peak values 40-60 mm, the maximum near 45 deg of flexion;
//   - Sheehan 2007 (J Biomech 40:1968, 34 subjects in vivo, dynamic MRI, FHA):
//     the arm rises from 20 to 50 mm as the knee extends;
//   - the seed's own dynamic-MRI subjects (Chapter 4, "Patellar Tendon Moment
//     Arms"): 25-46 mm;
//   - Dandridge et al. 2022 (J Orthop Res 40:799, 24 cadaver knees, the
//     instantaneous helical axis): mean 46 mm, larger in males by 5-10 mm, the
//     peak at 15 deg (female) to 29 deg (male) of flexion.
// Held: the arm at every 15 deg from 0 to 90 deg between the seed's in vivo
// lower end (25 mm) and Krevolin's largest peak (60 mm); its maximum in
// Krevolin's 40-60 mm and at 15-60 deg (between Dandridge's and Krevolin's
// peak angles). The model gives 45.6-53.7 mm, the maximum at 30 deg.
#include "diagnostics/PassiveTendonMomentArm.h"
#include "kneesim/LaxityStudy.h"
#include "kneesim/ModelFile.h"

#include <gtest/gtest.h>

#include <string>

using namespace kneesim;

TEST(PatellarTendonMomentArm, AlongThePassivePathIsInThePublishedBand) {
    const std::string studyFile = std::string(KNEESIM_MODEL_DIR) + "/studies/laxity.toml";
    const LaxityStudy study = loadLaxityStudy(studyFile);
    const LaxityRig rig(prepareLaxitySpec(loadModelSpec(study.modelFile), study.conditions, "test"));
    const PassiveTendonArmResult r = passiveTendonMomentArms(rig, study.options, {0, 15, 30, 45, 60, 75, 90});
    ASSERT_TRUE(r.ok) << r.failure;
    ASSERT_EQ(r.arms.size(), 7u);
    double maxArm = 0, maxAt = -1;
    for (const PassiveTendonArm& a : r.arms) {
        const std::string where = "at " + std::to_string(a.flexion_deg) + " deg: " + std::to_string(1e3 * a.armFha_m) +
                                  " mm (tension " + std::to_string(a.tension_N) + " N)";
        EXPECT_GE(a.armFha_m, 0.025) << where;
        EXPECT_LE(a.armFha_m, 0.060) << where;
        EXPECT_GT(a.tension_N, 1.0) << "the line of action needs a taut tendon, " << where;
        if (a.armFha_m > maxArm) maxArm = a.armFha_m, maxAt = a.flexion_deg;
    }
    EXPECT_GE(maxArm, 0.040);
    EXPECT_LE(maxArm, 0.060);
    EXPECT_GE(maxAt, 15.0) << "peak " << 1e3 * maxArm << " mm";
    EXPECT_LE(maxAt, 60.0) << "peak " << 1e3 * maxArm << " mm";
}
