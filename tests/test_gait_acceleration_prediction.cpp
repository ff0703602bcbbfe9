// CMC's linearized prediction of the knee's acceleration under the measured
// GRF. Each window asks its muscles for the forces at t + T that,
// by the window's linearization (baseline udot0 + capacities x forces), give
// Eq 17's desired accelerations; the forces are delivered (tests/diagnostics/
// gait_force_delivery: within 7-83 N), so at the window's end the acceleration
// Simbody gives the end state (realize Acceleration, the window's reserves and
// excitations) must be the desired one. Loading response of the kinematic
// knee (5-12.5 % of the cycle): the baseline there is 300-600 rad/s^2 of
// extension from the GRF, balanced by the muscles, so a linearization at the
// window's start pose (the leg then turns ~0.03 rad under a load whose point is
// fixed in the ground) missed by 25-70 rad/s^2 in every window (measured:
// mean 45), the linearization at the pose the window asks for at t + T by
// 4-12 (mean 7). The band (15) separates the two.
//
// The intact (6-dof) knee: CMC linearizes the constrained knee (secondary
// speeds held, patellar tendon a rod), whose baseline depends steeply on the
// knee's own configuration (ligaments, contact, patellar tendon): moving
// flexion one window's worth with the secondary coordinates held changes it by
// ~290 rad/s^2 in loading response (tests/diagnostics/
// gait_acceleration_prediction). At the start pose (the study's knee_pose =
// "start") the window's mean knee acceleration 2 (q1 - q0 - u0 T) / T^2, what
// the tracking sees, is 23-174 rad/s^2 from what Eq 17 asked (mean 99,
// 5-12.5 %; toward flexion from 7 %); with the free knee coordinates at their
// speeds (knee_pose = "speeds", consistent with the constrained capacities'
// held speeds) 2-44 (mean 16). The bands (30, 80) fail on the start pose. The study
// keeps "start" because "speeds" raises the reserves in pre-swing and swing
// (cmc/README.md, "Linearization pose"); this checks the prediction itself.
#include "kneesim/GaitStudy.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace kneesim;

TEST(GaitAccelerationPrediction, KneeAccelerationAtWindowEndIsTheDesiredInLoadingResponse) {
    GaitStudy st = loadGaitStudy(std::string(KNEESIM_MODEL_DIR) + "/studies/gait.toml");
    ASSERT_TRUE(st.settings.timeDependentLoadsAtWindowEnd);  // the study's loads_at = "window_end"
    st.duration_s = 0.135;
    double start_s = 0, cycle_s = 1;
    {
        const GaitCycle c = findStudyGaitCycle(st);
        start_s = c.start_s;
        cycle_s = c.duration_s();
    }
    double sumGap = 0, maxGap = 0;
    int n = 0;
    GaitProgress p;
    p.every = 1;
    p.report = [&](const KneeModel& model, const SimTK::State& s1, const MuscleCmcWindow& w, double) {
        const double percent = 100 * (w.time - start_s) / cycle_s;
        if (percent < 5 || percent > 12.5 || s1.getTime() <= w.time) return;
        const KneeModel::Coordinate& c = model.findCoordinate("knee_flexion");
        model.system().realize(s1, SimTK::Stage::Acceleration);
        const double delivered = c.sign * s1.getUDot()[model.uIndex(s1, c)];
        const double gap = std::abs(delivered - w.desiredAcceleration[1]);  // tracked[1] = knee_flexion
        std::printf("%.1f %%: desired %.1f, at the window's end %.1f rad/s^2\n", percent, w.desiredAcceleration[1],
                    delivered);
        sumGap += gap;
        maxGap = std::max(maxGap, gap);
        ++n;
    };
    const GaitKneeResult r = runGaitKnee(st, "kinematic", {}, p);
    ASSERT_FALSE(r.outcome.failed) << r.outcome.failure.cause;
    ASSERT_GE(n, 7);
    EXPECT_LT(sumGap / n, 15.0) << "mean |delivered - desired| knee acceleration over " << n << " windows";
    EXPECT_LT(maxGap, 40.0);
}

TEST(GaitAccelerationPrediction, IntactKneeWithFreeCoordinatesAtTheirSpeedsGetsTheDesiredMeanAcceleration) {
    GaitStudy st = loadGaitStudy(std::string(KNEESIM_MODEL_DIR) + "/studies/gait.toml");
    ASSERT_TRUE(st.settings.timeDependentLoadsAtWindowEnd);
    st.settings.kneePose = MuscleCmcSettings::KneePose::Speeds;
    st.duration_s = 0.135;
    double start_s = 0, cycle_s = 1;
    {
        const GaitCycle c = findStudyGaitCycle(st);
        start_s = c.start_s;
        cycle_s = c.duration_s();
    }
    double sumGap = 0, maxGap = 0;
    int n = 0;
    SimTK::Vector q0, u0;  // the window's start (the previous window's end)
    double t0 = -1;
    GaitProgress p;
    p.every = 1;
    p.report = [&](const KneeModel& model, const SimTK::State& s1, const MuscleCmcWindow& w, double) {
        const KneeModel::Coordinate& c = model.findCoordinate("knee_flexion");
        const double percent = 100 * (w.time - start_s) / cycle_s;
        if (percent >= 5 && percent <= 12.5 && s1.getTime() > w.time && std::abs(t0 - w.time) < 1e-9) {
            const double T = s1.getTime() - w.time;
            const int qi = model.qIndex(s1, c);
            const SimTK::UIndex ui = model.uIndex(s1, c);
            const double mean = c.sign * 2 * (s1.getQ()[qi] - q0[qi] - u0[ui] * T) / (T * T);
            const double gap = std::abs(mean - w.desiredAcceleration[1]);  // tracked[1] = knee_flexion
            std::printf("%.1f %%: desired %.1f, window mean %.1f rad/s^2\n", percent, w.desiredAcceleration[1], mean);
            sumGap += gap;
            maxGap = std::max(maxGap, gap);
            ++n;
        }
        q0 = s1.getQ();
        u0 = s1.getU();  // Bushing and knee: qdot = u
        t0 = s1.getTime();
    };
    const GaitKneeResult r = runGaitKnee(st, "intact", {}, p);
    ASSERT_FALSE(r.outcome.failed) << r.outcome.failure.cause;
    ASSERT_GE(n, 7);
    EXPECT_LT(sumGap / n, 30.0) << "mean |window mean - desired| knee acceleration over " << n << " windows";
    EXPECT_LT(maxGap, 80.0);
}
