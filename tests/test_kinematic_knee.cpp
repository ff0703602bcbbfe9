// The kinematic (1-dof) knee: chosen by data, it moves the tibia and the
// patella exactly as its spline table says (checked at the table's knots against
// the 6-dof joint's closed-form transform), with one knee coordinate.
#include "kneesim/InputError.h"
#include "kneesim/KinematicKnee.h"
#include "kneesim/KneeModel.h"
#include "kneesim/ModelFile.h"
#include "kneesim/ThelenMuscle.h"
#include "kneesim/TibiofemoralJoint.h"

#include <gtest/gtest.h>

using namespace kneesim;

TEST(KinematicKnee, FollowsItsTableAtTheKnots) {
    const std::string dir = std::string(KNEESIM_MODEL_DIR) + "/lower_limb/";
    KneeModel kin(loadModelSpec(dir + "lower_limb_kinematic.toml"));
    KneeModel six(loadModelSpec(dir + "lower_limb.toml"));
    ASSERT_TRUE(kin.hasKinematicKnee());
    EXPECT_FALSE(kin.ligaments());
    EXPECT_FALSE(kin.contact());
    EXPECT_EQ(kin.getNumMuscles(), 44);
    // The 6-dof knee has 5 more coordinates than the kinematic one.
    EXPECT_EQ(six.system().getDefaultState().getNQ() - kin.system().getDefaultState().getNQ(), 5);
    const KinematicKneeTable t = loadKinematicKneeTable(dir + "kinematic_knee.csv");
    SimTK::State s = kin.initialState();
    for (size_t i = 0; i < t.flexion_rad.size(); i += 4) {
        s.updQ()[kin.extensionQ(s)] = -t.flexion_rad[i];
        // The patella where the table puts it: the coupling constraint must then
        // hold exactly (its position error vanishes).
        s.updQ()[kin.patellofemoral().getFirstQIndex(s)] = t.patellaTy_m[i] - (-0.366);
        kin.system().realize(s, SimTK::Stage::Position);
        EXPECT_LT(s.getQErr().normInf(), 1e-12) << "row " << i;
        TibiofemoralCoordinates c;
        c.flexion_rad = t.flexion_rad[i];
        c.adduction_rad = t.adduction_rad[i];
        c.internalRotation_rad = t.internalRotation_rad[i];
        c.translation_m = SimTK::Vec3(t.tx_m[i], t.ty_m[i], t.tz_m[i]);
        const SimTK::Transform want = TibiofemoralJoint::transformFromCoordinates(c);
        const SimTK::Transform got = ~kin.body("femur").getBodyTransform(s) * kin.body("tibia").getBodyTransform(s);
        EXPECT_NEAR((got.p() - want.p()).norm(), 0, 1e-12) << "row " << i;
        EXPECT_NEAR((got.R().asMat33() - want.R().asMat33()).norm(), 0, 1e-12) << "row " << i;
    }
}

TEST(KinematicKnee, BadTablesAreNamed) {
    EXPECT_THROW(loadKinematicKneeTable(std::string(KNEESIM_MODEL_DIR) + "/knee/patellar_path.csv"), InputError);
}
