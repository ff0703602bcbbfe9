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
#include "kneesim/CartilageContact.h"
#include "kneesim/CmcRecorder.h"
#include "kneesim/InputError.h"
#include "kneesim/KneeModel.h"
#include "kneesim/LigamentSet.h"
#include "kneesim/KneeFlexionStudy.h"
#include "kneesim/KneeFlexionTask.h"
#include "kneesim/ModelFile.h"
#include "kneesim/MuscleCmc.h"
#include "kneesim/ThelenMuscle.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <iterator>
#include <utility>

using namespace kneesim;

namespace {
const std::string kModel = std::string(KNEESIM_MODEL_DIR) + "/lower_limb/lower_limb.toml";

// The patella's equation of motion along its 1-dof path (q: its rise along the
// path, m). Each element's generalized force on q is its tension times minus its
// length's rate with the patella alone moving at unit speed (-dL/dq: virtual
// work); gravity's is m g . dp_com/dq. Quadriceps (every muscle attached to
// the patella) + patellar tendon (every ligament bundle attached) + gravity
// must balance, up to the patella's inertia (0.1 kg), at every instant.
struct PatellaBalance {
    double time_s = 0;
    double quadricepsForce_N = 0, tendonForce_N = 0;  // summed tensions
    double quadricepsGeneralized_N = 0, tendonGeneralized_N = 0, gravityGeneralized_N = 0;
    double inertiaGeneralized_N = 0;              // (M udot)_q, from the forward dynamics
    double quadricepsLever = 0, tendonLever = 0;  // force-weighted |dL/dq| of each group
};

PatellaBalance patellaBalance(const KneeModel& model, const SimTK::State& s) {
    PatellaBalance b;
    b.time_s = s.getTime();
    const SimTK::MobilizedBody& patella = model.patellofemoral();
    SimTK::State unit = s;
    unit.updU() = 0;
    patella.setOneU(unit, 0, 1.0);  // the patella alone, at unit speed along its path
    model.system().realize(unit, SimTK::Stage::Velocity);
    model.system().realize(s, SimTK::Stage::Acceleration);
    for (int m = 0; m < model.getNumMuscles(); ++m) {
        const double dL = model.muscle(m).getLengtheningSpeed(unit), F = model.muscle(m).getTendonForce(s);
        if (std::abs(dL) < 1e-9) continue;
        b.quadricepsForce_N += F;
        b.quadricepsGeneralized_N += -F * dL;
        b.quadricepsLever += F * std::abs(dL);
    }
    const LigamentSet& L = *model.ligaments();
    for (int i = 0; i < L.getNumBundles(); ++i) {
        const double dL = L.getLengtheningSpeed(unit, i), T = L.getTension(s, i);
        if (std::abs(dL) < 1e-9) continue;
        b.tendonForce_N += T;
        b.tendonGeneralized_N += -T * dL;
        b.tendonLever += T * std::abs(dL);
    }
    b.quadricepsLever /= b.quadricepsForce_N;
    b.tendonLever /= b.tendonForce_N;
    const SimTK::Vec3 vCom = patella.findStationVelocityInGround(unit, patella.getBodyMassCenterStation(unit));
    b.gravityGeneralized_N = patella.getBodyMass(unit) * ~model.spec().gravity_m_per_s2 * vCom;
    // M udot + velocity terms along q (no applied force given: the residual
    // is the inertial side of the equations of motion).
    const SimTK::Vector noMobilityForces(s.getNU(), 0.0);
    const SimTK::Vector_<SimTK::SpatialVec> noBodyForces(model.matter().getNumBodies(),
                                                         SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0)));
    SimTK::Vector inertial;
    model.matter().calcResidualForceIgnoringConstraints(s, noMobilityForces, noBodyForces, s.getUDot(), inertial);
    b.inertiaGeneralized_N = inertial[patella.getFirstUIndex(s)];
    return b;
}

constexpr double kPatellaInstants_s[] = {0.5, 1.0, 1.5, 2.0};

struct TaskRun {
    std::vector<CmcTrackingSummary> summary;
    std::string failure;
    double reachedTime_s = 0;
    double maxVastusActivation = 0;
    double minKneeFlexion_deg = 1e9, maxKneeFlexion_deg = -1e9;
    double maxTotalContact_N = 0;
    std::vector<PatellaBalance> patella;  // at kPatellaInstants_s
    // Antagonist pairs at the knee and the ankle (moment arms of opposite sign,
    // both above 5 mm at the start) and their mean common activation above the
    // floor, mean over windows of min(a_i, a_j) - a_floor.
    std::vector<std::string> pairNames;
    std::vector<double> pairCommonActivation;
    double meanTibialisAnteriorActivation = 0;
    int windows = 0;
};

TaskRun runTask(AccelerationCapacity::Mode mode, double duration_s) {
    KneeModel model(loadModelSpec(kModel));
    const KneeFlexionStudy study = loadKneeFlexionStudy(std::string(KNEESIM_MODEL_DIR) + "/studies/knee_flexion.toml");
    KneeFlexionTaskOptions o = study.task;
    std::vector<MuscleCmcTarget> targets = setUpKneeFlexionTask(model, o);
    MuscleCmcSettings settings = study.settings;  // the study's window and activation-change cost
    settings.capacityMode = mode;
    MuscleCmc cmc(model, targets, settings);
    SimTK::State s = kneeFlexionTaskInitialState(model, o);
    CmcRecorder rec(model, cmc);
    TaskRun r;
    const int vl = model.findMuscle("vastus_lateralis"), ta = model.findMuscle("tibialis_anterior");
    // Antagonist pairs from the moment arms at the start: r = -dL/dq.
    std::vector<std::pair<int, int>> pairs;
    {
        SimTK::State st = s;
        for (const char* c : {"knee_flexion", "ankle_angle"}) {
            const KneeModel::Coordinate& k = model.findCoordinate(c);
            SimTK::State unit = st;
            unit.updU() = 0;
            unit.updU()[model.uIndex(unit, k)] = k.sign;  // the user's coordinate at unit speed
            model.system().realize(unit, SimTK::Stage::Velocity);
            for (int i = 0; i < model.getNumMuscles(); ++i)
                for (int j = i + 1; j < model.getNumMuscles(); ++j) {
                    const double ri = -model.muscle(i).getLengtheningSpeed(unit);
                    const double rj = -model.muscle(j).getLengtheningSpeed(unit);
                    if (std::abs(ri) > 0.005 && std::abs(rj) > 0.005 && ri * rj < 0) {
                        pairs.emplace_back(i, j);
                        r.pairNames.push_back(std::string(c) + ": " + model.muscle(i).getParams().name + " / " +
                                              model.muscle(j).getParams().name);
                    }
                }
        }
        r.pairCommonActivation.assign(pairs.size(), 0.0);
    }
    size_t nextInstant = 0;
    try {
        cmc.initializeActivations(s);
        cmc.run(s, duration_s, [&](const SimTK::State& st, const MuscleCmcWindow& w) {
            rec.record(st, w, 0.0);
            ++r.windows;
            for (size_t p = 0; p < pairs.size(); ++p) {
                const ThelenMuscle &a = model.muscle(pairs[p].first), &b = model.muscle(pairs[p].second);
                r.pairCommonActivation[p] += std::min(a.getActivation(st) - a.getParams().minimumActivation,
                                                      b.getActivation(st) - b.getParams().minimumActivation);
            }
            r.meanTibialisAnteriorActivation += model.muscle(ta).getActivation(st);
            if (const CartilageContact* C = model.contact()) {
                double total = 0;
                for (int p = 0; p < C->getNumPlanes(); ++p) total += C->getNormalForce(st, p);
                r.maxTotalContact_N = std::max(r.maxTotalContact_N, total);
            }
            if (nextInstant < std::size(kPatellaInstants_s) && st.getTime() > kPatellaInstants_s[nextInstant] - 1e-9) {
                r.patella.push_back(patellaBalance(model, st));
                ++nextInstant;
            }
            r.maxVastusActivation = std::max(r.maxVastusActivation, model.muscle(vl).getActivation(st));
            r.minKneeFlexion_deg = std::min(r.minKneeFlexion_deg, w.value[0] * 180 / SimTK::Pi);
            r.maxKneeFlexion_deg = std::max(r.maxKneeFlexion_deg, w.value[0] * 180 / SimTK::Pi);
        });
    } catch (const CmcError& e) {
        r.failure = e.what();
    }
    r.reachedTime_s = s.getTime();
    r.summary = rec.summarize(0.0);
    for (double& c : r.pairCommonActivation) c /= std::max(r.windows, 1);
    r.meanTibialisAnteriorActivation /= std::max(r.windows, 1);
    return r;
}

// The default study's run (constrained capacities, one full cycle), shared by
// the tests that read it.
const TaskRun& constrainedCycle() {
    static const TaskRun run = runTask(AccelerationCapacity::Mode::KneeConstrained, 2.0);
    return run;
}
}  // namespace

TEST(CmcKneeFlexion, ConstrainedCapacitiesTrackTheSeedsTaskWithMuscles) {
    const TaskRun& r = constrainedCycle();  // one full cycle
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
    // The ankle stays near its angle (the study's: the seed's 30 deg of
    // dorsiflexion) while the knee moves the gastrocnemii.
    EXPECT_LT(ankle.meanAbsError, 2.0);  // measured 0.8 deg
    EXPECT_LT(ankle.maxAbsError, 5.0);   // measured 2.8 deg
    // Muscles, not reserves, do the work: the knee reserve stays below 5 % of
    // the shank and foot's gravity moment (about 9 N m here) ...
    EXPECT_LT(knee.maxAbsReserve, 0.45);
    // ... and the quadriceps carry the shank (supine: gravity flexes the knee).
    EXPECT_GT(r.maxVastusActivation, 0.05);
    EXPECT_LT(ankle.rmsReserve, 1.0);  // N m, vs ~1.5 N m of gravity on the foot
}

TEST(CmcKneeFlexion, NoAntagonistPairCoContractsUnderGravityAlone) {
    // Supine, gravity only (~9 N m at the knee, ~1.5 N m at the ankle): the
    // seed's formulation (activation_change_time_s = 0) reached 2366 N of
    // tibiofemoral contact, tibialis anterior 0.38 mean activation against
    // soleus 0.19, from excitations ringing window to window (cmc/README.md).
    const TaskRun& r = constrainedCycle();
    ASSERT_TRUE(r.failure.empty()) << r.failure;
    // Measured with the revision-3 knee: 614 N, 0.010 (4 s run, kneesim-cmc);
    // 854 N, 0.016 before the patellar tendon and mesh revisions 3.
    EXPECT_LT(r.maxTotalContact_N, 1000.0);
    EXPECT_LT(r.meanTibialisAnteriorActivation, 0.1);
    // A pair co-contracts when both muscles are, on average over the cycle,
    // 0.05 (5 % of full activation) above their floor at once: the activation
    // that holds the shank is ~0.05-0.1 in the vastii alone.
    ASSERT_GT(r.pairNames.size(), 20u);  // knee flexors x extensors, dorsi- x plantarflexors
    for (size_t p = 0; p < r.pairNames.size(); ++p) EXPECT_LT(r.pairCommonActivation[p], 0.05) << r.pairNames[p];
}

TEST(CmcKneeFlexion, ThePatellarTendonForceBalancesTheQuadricepsAlongThePatellasPath) {
    // Along the patella's 1-dof path: quadriceps + patellar tendon + gravity =
    // the patella's inertia (small), at several instants of the cycle. The
    // tendon's force then follows from the quadriceps' through the ratio of
    // the two groups' length rates along the path (the path's lever):
    //   F_tendon / F_quadriceps = |dL_q/dq| / |dL_t/dq|  (lines of action as
    // the path moves them), so a tendon force above the quadriceps' (865 N vs
    // 627 N in the seed's co-contracting run) is the path's geometry, not a
    // reporting error or a missing force. Measured here: residual = inertia to
    // rounding, under 1 % of the forces; ratio 1.26 at 5 deg, 1.39 at 25 deg,
    // 1.22 at 45 deg with the revision 1-2 tendon (97.7 mm), 0.84-1.04 with the
    // revision-3 tendon (48.7 mm, PATELLAR_PATH.md). Published ratios fall with flexion and exceed 1 only near
    // extension (Buff, Jones and Hungerford 1988, J Biomech 21:17: F_t/F_q = 1.16
    // at 10 deg, 0.65 at 70 deg): the path's lever is the patellar data's
    // question (the patellar tendon's revision 3), not asserted here.
    const TaskRun& r = constrainedCycle();
    ASSERT_TRUE(r.failure.empty()) << r.failure;
    ASSERT_EQ(r.patella.size(), std::size(kPatellaInstants_s));
    for (const PatellaBalance& b : r.patella) {
        const double residual = b.quadricepsGeneralized_N + b.tendonGeneralized_N + b.gravityGeneralized_N;
        EXPECT_GT(b.quadricepsForce_N, 100.0) << b.time_s;    // the quadriceps hold the shank
        EXPECT_GT(b.quadricepsGeneralized_N, 0) << b.time_s;  // they raise the patella
        EXPECT_LT(b.tendonGeneralized_N, 0) << b.time_s;      // the tendon pulls it down
        // Static balance to 1 % of the quadriceps' generalized force; what is
        // left is the patella's inertia, which the forward dynamics gives.
        EXPECT_LT(std::abs(residual), 0.01 * b.quadricepsGeneralized_N) << b.time_s;
        EXPECT_NEAR(residual, b.inertiaGeneralized_N, 1e-6 * b.quadricepsGeneralized_N + 1e-3) << b.time_s;
        // The force ratio is the lever ratio of the path plus the share of the
        // patella's weight and inertia: F_t lever_t = F_q lever_q + G - I
        // (the patella's weight moves the ratio by ~1 % at this load).
        const double gravityAndInertiaShare =
            (b.gravityGeneralized_N - b.inertiaGeneralized_N) / (b.quadricepsForce_N * b.tendonLever);
        EXPECT_NEAR(b.tendonForce_N / b.quadricepsForce_N, b.quadricepsLever / b.tendonLever + gravityAndInertiaShare,
                    1e-3 * b.quadricepsLever / b.tendonLever)
            << b.time_s;
        std::printf(
            "t = %.2f s: quadriceps %.0f N, patellar tendon %.0f N (ratio %.3f), levers %.3f / %.3f "
            "(ratio %.3f), residual %.3g N, inertia %.3g N\n",
            b.time_s, b.quadricepsForce_N, b.tendonForce_N, b.tendonForce_N / b.quadricepsForce_N, b.quadricepsLever,
            b.tendonLever, b.quadricepsLever / b.tendonLever, residual, b.inertiaGeneralized_N);
    }
}

TEST(CmcKneeFlexion, PlainCapacitiesCannotExtendTheKneeWithMuscles) {
    const TaskRun r = runTask(AccelerationCapacity::Mode::Plain, 0.6);
    const CmcTrackingSummary& knee = r.summary[0];
    const bool failed = !r.failure.empty();
    // Either the optimization itself finds no muscle solution, or the reserve
    // (not a muscle) extends the knee: any other failure is a different bug.
    EXPECT_TRUE((failed && r.failure.find("static optimization") != std::string::npos) || knee.maxAbsReserve > 5.0)
        << r.failure << "\n"
        << "plain CMC tracked like the constrained one: mean error " << knee.meanAbsError << " deg, reserve max "
        << knee.maxAbsReserve << " N m";
}

TEST(CmcKneeFlexion, APrescribedHipIsFollowedWhileTheKneeIsTracked) {
    // Prescribed coordinates as a CMC input: the hip swings 20 +- 10 deg at
    // 0.5 Hz (a Simbody PrescribedMotion, so it enters the capacities as a
    // constraint) while CMC tracks the knee.
    KneeModel model(loadModelSpec(kModel));
    KneeFlexionTaskOptions o = loadKneeFlexionStudy(std::string(KNEESIM_MODEL_DIR) + "/studies/knee_flexion.toml").task;
    const double deg = SimTK::Pi / 180;
    o.prescribed["hip_flexion"] = std::make_shared<SimTK::Function::Sinusoid>(10 * deg, SimTK::Pi, 0.0);
    // Sinusoid has no offset: hip = 20 deg + 10 sin(pi t) as the sum of two.
    struct Offset : SimTK::Function {
        std::shared_ptr<const SimTK::Function> f;
        double c;
        double calcValue(const SimTK::Vector& x) const override { return c + f->calcValue(x); }
        double calcDerivative(const SimTK::Array_<int>& d, const SimTK::Vector& x) const override {
            return f->calcDerivative(d, x);
        }
        int getArgumentSize() const override { return 1; }
        int getMaxDerivativeOrder() const override { return 10; }
    };
    auto hip = std::make_shared<Offset>();
    hip->f = o.prescribed["hip_flexion"];
    hip->c = 20 * deg;
    o.prescribed["hip_flexion"] = hip;
    MuscleCmc cmc(model, setUpKneeFlexionTask(model, o));
    SimTK::State s = kneeFlexionTaskInitialState(model, o);
    cmc.initializeActivations(s);
    const KneeModel::Coordinate& hipC = model.findCoordinate("hip_flexion");
    double hipError = 0, kneeError = 0;
    int n = 0;
    cmc.run(s, 1.0, [&](const SimTK::State& st, const MuscleCmcWindow& w) {
        const double expected = 20 * deg + 10 * deg * std::sin(SimTK::Pi * st.getTime());
        hipError = std::max(hipError, std::abs(model.coordinateValue(st, hipC) - expected));
        kneeError += std::abs(w.error[0]);
        ++n;
    });
    EXPECT_LT(hipError, 1e-4);            // rad
    EXPECT_LT(kneeError / n / deg, 2.0);  // deg
    // An unknown or non-task coordinate is refused by name.
    KneeModel other(loadModelSpec(kModel));
    KneeFlexionTaskOptions bad =
        loadKneeFlexionStudy(std::string(KNEESIM_MODEL_DIR) + "/studies/knee_flexion.toml").task;
    bad.prescribed["knee_tx"] = hip;
    EXPECT_THROW(setUpKneeFlexionTask(other, bad), InputError);
}
