// The seed's Chapter 4 knee-flexion task under CMC on the 44-muscle lower limb
// with the 6-dof knee (KneeFlexionTask, MuscleCmc): pelvis and hip held, knee
// flexion tracked along a 0.5 Hz sine between 5 and 45 deg, ankle tracked at a
// fixed angle, the five secondary knee coordinates and the patella free.
//  - With the seed's constrained capacities: mean absolute knee error under
//    2 deg over a full cycle (the seed's figure), the ankle kept near its angle,
//    and the reserves idle (they are 1 N m per unit control at unit cost, so
//    any real use would show).
//  - Plain CMC (no capacity constraints): the vastii have no capacity on the
//    knee, so the controller cannot extend it with muscles; it fails, or the
//    reserve or the error grows (the seed's reason for the change).
#include "kneesim/CmcRecorder.h"
#include "kneesim/KneeFlexionTask.h"
#include "kneesim/ModelFile.h"
#include "kneesim/MuscleCmc.h"
#include "kneesim/ThelenMuscle.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace kneesim;

namespace {
const std::string kModel = std::string(KNEESIM_MODEL_DIR) + "/lower_limb/lower_limb.toml";

struct TaskRun {
    std::vector<CmcTrackingSummary> summary;
    std::string failure;
    double reachedTime_s = 0;
    double maxVastusActivation = 0;
    double minKneeFlexion_deg = 1e9, maxKneeFlexion_deg = -1e9;
};

TaskRun runTask(AccelerationCapacity::Mode mode, double duration_s) {
    KneeModel model(loadModelSpec(kModel));
    KneeFlexionTaskOptions o;
    std::vector<MuscleCmcTarget> targets = setUpKneeFlexionTask(model, o);
    MuscleCmcSettings settings;
    settings.capacityMode = mode;
    MuscleCmc cmc(model, targets, settings);
    SimTK::State s = kneeFlexionTaskInitialState(model, o);
    CmcRecorder rec(model, cmc);
    TaskRun r;
    const int vl = model.findMuscle("vastus_lateralis");
    try {
        cmc.initializeActivations(s);
        cmc.run(s, duration_s, [&](const SimTK::State& st, const MuscleCmcWindow& w) {
            rec.record(st, w, 0.0);
            r.maxVastusActivation = std::max(r.maxVastusActivation, model.muscle(vl).getActivation(st));
            r.minKneeFlexion_deg = std::min(r.minKneeFlexion_deg, w.value[0] * 180 / SimTK::Pi);
            r.maxKneeFlexion_deg = std::max(r.maxKneeFlexion_deg, w.value[0] * 180 / SimTK::Pi);
        });
    } catch (const MuscleCmcError& e) {
        r.failure = e.what();
    }
    r.reachedTime_s = s.getTime();
    r.summary = rec.summarize(0.0);
    return r;
}
}  // namespace

TEST(CmcKneeFlexion, ConstrainedCapacitiesTrackTheSeedsTaskWithMuscles) {
    const TaskRun r = runTask(AccelerationCapacity::Mode::KneeConstrained, 2.0);  // one full cycle
    ASSERT_TRUE(r.failure.empty()) << r.failure;
    ASSERT_EQ(r.summary.size(), 2u);
    const CmcTrackingSummary& knee = r.summary[0];
    const CmcTrackingSummary& ankle = r.summary[1];
    EXPECT_EQ(knee.coordinate, "knee_flexion");
    EXPECT_LT(knee.meanAbsError, 2.0);  // deg, the seed's figure
    EXPECT_LT(knee.maxAbsError, 4.0);
    // The motion really happened (not a standstill near the start).
    EXPECT_LT(r.minKneeFlexion_deg, 7.0);
    EXPECT_GT(r.maxKneeFlexion_deg, 43.0);
    // The ankle stays near -30 deg while the knee moves the gastrocnemii.
    EXPECT_LT(ankle.meanAbsError, 2.0);  // measured 0.8 deg
    EXPECT_LT(ankle.maxAbsError, 5.0);   // measured 2.8 deg
    // Muscles, not reserves, do the work: the knee reserve stays below 5 % of
    // the shank and foot's gravity moment (about 9 N m here) ...
    EXPECT_LT(knee.maxAbsReserve, 0.45);
    // ... and the quadriceps carry the shank (supine: gravity flexes the knee).
    EXPECT_GT(r.maxVastusActivation, 0.05);
    EXPECT_LT(ankle.rmsReserve, 1.0);  // N m, vs ~1.5 N m of gravity on the foot
}

TEST(CmcKneeFlexion, PlainCapacitiesCannotExtendTheKneeWithMuscles) {
    const TaskRun r = runTask(AccelerationCapacity::Mode::Plain, 0.6);
    const CmcTrackingSummary& knee = r.summary[0];
    const bool failed = !r.failure.empty();
    EXPECT_TRUE(failed || knee.meanAbsError > 2.0 || knee.maxAbsReserve > 5.0)
        << "plain CMC tracked like the constrained one: mean error " << knee.meanAbsError << " deg, reserve max "
        << knee.maxAbsReserve << " N m";
}
