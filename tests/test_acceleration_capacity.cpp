// Acceleration capacity with the seed's constraint-based CMC modification: with
// the knee constraints enabled for the moment, a quadriceps force accelerates
// knee extension as it would through a kinematic knee; without them (plain CMC)
// it does not at all, because the patellar tendon must stretch before the tibia
// feels the force.
// - Mode::KneeConstrained holds the secondary coordinates at their current
//   speed: exact against a kinematic knee with the same instantaneous kinematics
//   (second test), but against the passive-envelope kinematic knee (first test)
//   the quadriceps capacities are only 0.50-0.76 of its values: its secondary
//   coordinates move with flexion (d x / d flexion != 0), which changes the
//   effective moment arm and inertia. (0.69-0.78 before the femur mesh moved
//   9 mm posterior for the laxity suite: the intact knee's passive
//   envelope now drops the tibia ~9 mm and rotates it ~25 deg internally over
//   0-45 deg as the PCL tightens; the bound below went from 0.6 to 0.45.)
// - Mode::KneeCoupled ties the secondaries and the patella to flexion by that
//   table's slopes: within 10 % of the passive-envelope kinematic knee for the
//   quadriceps, hamstrings and gastrocnemius (the requirement).
// - compute() (one factorization, a dot product per muscle) equals
//   computeReference() (one calcAcceleration per muscle) to 1e-9.
#include "kneesim/AccelerationCapacity.h"
#include "kneesim/KinematicKnee.h"
#include "kneesim/KneeModel.h"
#include "kneesim/ModelFile.h"
#include "support/AllocationCounter.h"
#include "kneesim/TibiofemoralJoint.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

using namespace kneesim;

namespace {
const std::string kDir = std::string(KNEESIM_MODEL_DIR) + "/lower_limb/";

// The posture of the seed's knee-flexion task: hip flexed 20 deg, knee flexed
// to a table row's angle, the rest at its defaults; the 6-dof knee's secondary
// coordinates and the patella placed where the kinematic table has them.
void setPosture(KneeModel& m, SimTK::State& s, const KinematicKneeTable& t, size_t row) {
    const SimTK::MobilizedBody& femur = m.body("femur");
    femur.setOneQ(s, SimTK::MobilizerQIndex(0), 20 * SimTK::Pi / 180);  // hip flexion (about z first)
    if (m.hasTibiofemoralJoint()) {
        TibiofemoralCoordinates c;
        c.flexion_rad = t.flexion_rad[row];
        c.adduction_rad = t.adduction_rad[row];
        c.internalRotation_rad = t.internalRotation_rad[row];
        c.translation_m = SimTK::Vec3(t.tx_m[row], t.ty_m[row], t.tz_m[row]);
        TibiofemoralJoint::setCoordinates(s, m.tibiofemoral(), c);
    } else {
        s.updQ()[m.extensionQ(s)] = -t.flexion_rad[row];
    }
    s.updQ()[m.patellofemoral().getFirstQIndex(s)] = t.patellaTy_m[row] + 0.366;
    s.updU() = 0;
    m.system().realize(s, SimTK::Stage::Velocity);
}
}  // namespace

TEST(AccelerationCapacity, KneeConstraintsLetTheVastiiReachTheTibia) {
    KneeModel six(loadModelSpec(kDir + "lower_limb.toml"));
    KneeModel kin(loadModelSpec(kDir + "lower_limb_kinematic.toml"));
    for (KneeModel* m : {&six, &kin}) {  // pelvis fixed, hip held (the seed's knee-flexion task)
        m->holdMobilizer("pelvis");
        m->holdMobilizer("femur");
    }
    const KinematicKneeTable t = loadKinematicKneeTable(kDir + "kinematic_knee.csv");
    AccelerationCapacity capSix(six, t), capKin(kin);
    for (size_t row : {size_t(4), size_t(6), size_t(9)}) {  // 20, 30, 45 deg
        SimTK::State s6 = six.system().getDefaultState(), sk = kin.system().getDefaultState();
        setPosture(six, s6, t, row);
        setPosture(kin, sk, t, row);
        SimTK::Matrix cPlain, cCons, cCoupled, cKin;
        const std::vector<SimTK::UIndex> ext6 = {SimTK::UIndex(int(six.extensionQ(s6)))};
        capSix.compute(s6, ext6, AccelerationCapacity::Mode::Plain, cPlain);
        capSix.compute(s6, ext6, AccelerationCapacity::Mode::KneeConstrained, cCons);
        capSix.compute(s6, ext6, AccelerationCapacity::Mode::KneeCoupled, cCoupled);
        capKin.compute(sk, {SimTK::UIndex(int(kin.extensionQ(sk)))}, AccelerationCapacity::Mode::Plain, cKin);
        for (const char* name : {"vastus_lateralis", "vastus_medialis", "vastus_intermedius", "rectus_femoris"}) {
            const int m6 = six.findMuscle(name), mk = kin.findMuscle(name);
            const double plain = cPlain(0, m6), cons = cCons(0, m6), kinematic = cKin(0, mk);
            std::printf(
                "%5.1f deg %-20s extension capacity (rad/s^2 per N): kinematic %.4f, constrained %.4f, plain %.5f\n",
                t.flexion_rad[row] * 180 / SimTK::Pi, name, kinematic, cons, plain);
            EXPECT_GT(kinematic, 0) << name << ": a knee extensor must accelerate extension";
            // The speed-holding constraints: 0.50-0.76 of the passive-envelope knee.
            EXPECT_GT(cons, 0.45 * kinematic) << name;
            EXPECT_LT(cons, 1.0 * kinematic) << name;
            EXPECT_LT(std::abs(plain), 1e-6 * std::abs(kinematic)) << name;
        }
        // The passive-path coupling: the 10 %, for extensors and flexors.
        for (const char* name :
             {"vastus_lateralis", "vastus_medialis", "vastus_intermedius", "rectus_femoris", "semimembranosus",
              "semitendinosus", "biceps_femoris_long_head", "biceps_femoris_short_head", "gastrocnemius_medial_head",
              "gastrocnemius_lateral_head"}) {
            const int m6 = six.findMuscle(name), mk = kin.findMuscle(name);
            const double kinematic = cKin(0, mk), coupled = cCoupled(0, m6), cons = cCons(0, m6);
            std::printf(
                "%5.1f deg %-26s extension capacity: kinematic %+.4f, coupled %+.4f (ratio %.6f), "
                "constrained %+.4f (ratio %.4f)\n",
                t.flexion_rad[row] * 180 / SimTK::Pi, name, kinematic, coupled, coupled / kinematic, cons,
                cons / kinematic);
            EXPECT_GT(std::abs(kinematic), 1e-3) << name;
            EXPECT_NEAR(coupled, kinematic, 0.10 * std::abs(kinematic)) << name;
            // On the table's path the coupling gives the kinematic knee's own
            // velocity Jacobian (same splines), so the match is to rounding.
            EXPECT_NEAR(coupled, kinematic, 1e-6 * std::abs(kinematic)) << name;
        }
        // The knee constraints and the coupling are enabled only on the
        // capacity's own State copies: s6 keeps the model's defaults (disabled).
        const SimTK::State defaults = six.system().getDefaultState();
        for (int c = 0; c < six.matter().getNumConstraints(); ++c) {
            const SimTK::ConstraintIndex ci(c);
            EXPECT_EQ(six.matter().getConstraint(ci).isDisabled(s6),
                      six.matter().getConstraint(ci).isDisabled(defaults));
        }
    }
}

TEST(AccelerationCapacity, MatchesAKinematicKneeWithTheSameInstantaneousKinematics) {
    // A kinematic knee whose secondary coordinates stay at the posture's values
    // and whose patella keeps the patellar tendon's length: the kinematics the
    // knee constraints impose for the moment. Its capacities must match the
    // constrained 6-dof knee's (the seed's modification makes the compliant knee
    // "see" through to the tibia exactly as a kinematic joint would).
    KneeModel six(loadModelSpec(kDir + "lower_limb.toml"));
    six.holdMobilizer("pelvis");
    six.holdMobilizer("femur");
    AccelerationCapacity capSix(six);
    const KinematicKneeTable t = loadKinematicKneeTable(kDir + "kinematic_knee.csv");
    const size_t row = 6;  // 30 deg
    SimTK::State s6 = six.system().getDefaultState();
    setPosture(six, s6, t, row);
    // The patellar tendon's length at this posture, then the patella that keeps
    // it over a +-15 deg flexion range with the secondary coordinates frozen.
    const LigamentSpec& pt = *six.spec().findLigament("patlig");
    auto tendon = [&](const SimTK::State& st) {
        return (six.body(pt.origin.body).findStationLocationInGround(st, pt.origin.point_m) -
                six.body(pt.insertion.body).findStationLocationInGround(st, pt.insertion.point_m))
            .norm();
    };
    const double L0 = tendon(s6);
    const std::string csv = std::string(KNEESIM_TEST_TMP_DIR) + "/frozen_kinematic_knee.csv";
    std::filesystem::create_directories(KNEESIM_TEST_TMP_DIR);
    std::ofstream out(csv);
    out << "knee_flexion_rad,knee_adduction_rad,knee_internal_rotation_rad,knee_tx_m,knee_ty_m,knee_tz_m,patella_ty_"
           "m\n";
    SimTK::State w = s6;
    for (int k = -3; k <= 3; ++k) {
        const double flex = t.flexion_rad[row] + k * 5 * SimTK::Pi / 180;
        w.updQ()[six.extensionQ(w)] = -flex;
        const SimTK::QIndex qp = six.patellofemoral().getFirstQIndex(w);
        double lo = -0.08, hi = 0.03;
        for (int i = 0; i < 60; ++i) {
            const double mid = 0.5 * (lo + hi);
            w.updQ()[qp] = mid;
            six.system().realize(w, SimTK::Stage::Position);
            (tendon(w) > L0 ? hi : lo) = mid;
        }
        char line[256];
        std::snprintf(line, sizeof line, "%.12f,%.12f,%.12f,%.12f,%.12f,%.12f,%.12f\n", flex, t.adduction_rad[row],
                      t.internalRotation_rad[row], t.tx_m[row], t.ty_m[row], t.tz_m[row], 0.5 * (lo + hi) - 0.366);
        out << line;
    }
    out.close();
    const std::string variant = std::string(KNEESIM_TEST_TMP_DIR) + "/frozen_kinematic.toml";
    std::ofstream(variant) << "base = \"" << kDir
                           << "lower_limb.toml\"\nremove_all_ligaments = true\nremove_contact = true\n"
                           << "[joint_overrides.tibiofemoral]\ntype = \"kinematic_tibiofemoral\"\ncoupling_file = \""
                           << csv << "\"\n";
    KneeModel kin(loadModelSpec(variant));
    kin.holdMobilizer("pelvis");
    kin.holdMobilizer("femur");
    AccelerationCapacity capKin(kin);
    const KinematicKneeTable tf = loadKinematicKneeTable(csv);
    SimTK::State sk = kin.system().getDefaultState();
    setPosture(kin, sk, tf, 3);
    SimTK::Matrix cCons, cKin;
    capSix.compute(s6, {SimTK::UIndex(int(six.extensionQ(s6)))}, AccelerationCapacity::Mode::KneeConstrained, cCons);
    capKin.compute(sk, {SimTK::UIndex(int(kin.extensionQ(sk)))}, AccelerationCapacity::Mode::Plain, cKin);
    for (const char* name : {"vastus_lateralis", "vastus_medialis", "vastus_intermedius", "rectus_femoris",
                             "semimembranosus", "biceps_femoris_short_head", "gastrocnemius_medial_head"}) {
        const double cons = cCons(0, six.findMuscle(name)), kinematic = cKin(0, kin.findMuscle(name));
        std::printf("30 deg %-26s extension capacity: frozen kinematic %.4f, constrained 6-dof %.4f\n", name, kinematic,
                    cons);
        EXPECT_NEAR(cons, kinematic, 0.10 * std::abs(kinematic)) << name;
    }
}

namespace {
// |fast - reference| <= 1e-9 of the largest reference entry in the row (the
// capacities of one tracked coordinate, whose near-zero entries, e.g. a plain
// vastus on extension, have no relative precision of their own). A row that is
// zero to rounding (a speed the constraints hold) must be so in both.
void expectSameCapacities(const SimTK::Matrix& fast, const SimTK::Matrix& ref, const char* what) {
    ASSERT_EQ(fast.nrow(), ref.nrow());
    ASSERT_EQ(fast.ncol(), ref.ncol());
    double matrixScale = 0;
    for (int k = 0; k < ref.nrow(); ++k)
        for (int m = 0; m < ref.ncol(); ++m) matrixScale = std::max(matrixScale, std::abs(ref(k, m)));
    for (int k = 0; k < ref.nrow(); ++k) {
        double scale = 0, worst = 0, fastMax = 0;
        for (int m = 0; m < ref.ncol(); ++m) {
            scale = std::max(scale, std::abs(ref(k, m)));
            worst = std::max(worst, std::abs(fast(k, m) - ref(k, m)));
            fastMax = std::max(fastMax, std::abs(fast(k, m)));
        }
        if (scale < 1e-12 * matrixScale) {
            std::printf("%-44s tracked %d: held (max |reference| %.1e, max |fast| %.1e)\n", what, k, scale, fastMax);
            EXPECT_LT(fastMax, 1e-12 * matrixScale) << what << " row " << k;
            continue;
        }
        std::printf("%-44s tracked %d: max |fast - reference| / max |reference| = %.2e (scale %.3g)\n", what, k,
                    worst / scale, scale);
        EXPECT_LE(worst, 1e-9 * scale) << what << " row " << k;
    }
}
}  // namespace

TEST(AccelerationCapacity, OneFactorizationEqualsOneCalcAccelerationPerMuscle) {
    KneeModel six(loadModelSpec(kDir + "lower_limb.toml"));
    KneeModel kin(loadModelSpec(kDir + "lower_limb_kinematic.toml"));
    for (KneeModel* m : {&six, &kin}) {
        m->holdMobilizer("pelvis");
        m->holdMobilizer("femur");
    }
    const KinematicKneeTable t = loadKinematicKneeTable(kDir + "kinematic_knee.csv");
    AccelerationCapacity capSix(six, t), capKin(kin);
    using Mode = AccelerationCapacity::Mode;
    const std::pair<Mode, const char*> modes[] = {
        {Mode::Plain, "plain"}, {Mode::KneeConstrained, "constrained"}, {Mode::KneeCoupled, "coupled"}};
    for (size_t row : {size_t(0), size_t(6), size_t(12), size_t(20)}) {  // 0, 30, 60, 100 deg
        for (bool moving : {false, true}) {
            SimTK::State s6 = six.system().getDefaultState(), sk = kin.system().getDefaultState();
            setPosture(six, s6, t, row);
            setPosture(kin, sk, t, row);
            if (moving) {  // off the table's path and with speeds: velocity terms must cancel
                for (SimTK::QIndex q : six.secondaryKneeQs(s6)) s6.updQ()[q] += 0.002;
                const SimTK::UIndex knee = six.tibiofemoral().getFirstUIndex(s6);
                for (int i = 0; i < 6; ++i)  // flexing at 2 rad/s, secondaries moving
                    s6.updU()[knee + i] = i == TibiofemoralJoint::Extension ? -2.0 : 0.05;
                s6.updU()[six.patellofemoral().getFirstUIndex(s6)] = 0.05;
                sk.updU()[kin.kinematicKnee().getFirstUIndex(sk)] = -2.0;
                six.system().realize(s6, SimTK::Stage::Velocity);
                kin.system().realize(sk, SimTK::Stage::Velocity);
            }
            // Knee extension, the patella, a secondary knee speed and the ankle.
            const SimTK::UIndex knee = six.tibiofemoral().getFirstUIndex(s6);
            const std::vector<SimTK::UIndex> tracked = {
                SimTK::UIndex(knee + TibiofemoralJoint::Extension), six.patellofemoral().getFirstUIndex(s6),
                SimTK::UIndex(knee + TibiofemoralJoint::Adduction), six.body("talus").getFirstUIndex(s6)};
            for (const auto& [mode, name] : modes) {
                SimTK::Matrix fast, ref;
                capSix.compute(s6, tracked, mode, fast);
                capSix.computeReference(s6, tracked, mode, ref);
                char what[96];
                std::snprintf(what, sizeof what, "6-dof %s, %.0f deg%s", name, t.flexion_rad[row] * 180 / SimTK::Pi,
                              moving ? ", moving" : "");
                expectSameCapacities(fast, ref, what);
            }
            SimTK::Matrix fast, ref;
            const std::vector<SimTK::UIndex> trackedKin = {kin.kinematicKnee().getFirstUIndex(sk),
                                                           kin.body("talus").getFirstUIndex(sk)};
            capKin.compute(sk, trackedKin, Mode::Plain, fast);
            capKin.computeReference(sk, trackedKin, Mode::Plain, ref);
            expectSameCapacities(fast, ref, moving ? "kinematic knee, moving" : "kinematic knee");
        }
    }
}

// compute() keeps its State copies between calls and refreshes only time, q
// and u: it must still follow the caller's Instance-stage changes (constraints
// switched off, a mobilizer locked), and treat redundant constraints as
// Simbody does.
TEST(AccelerationCapacity, FollowsTheCallersConstraintsLocksAndRedundancy) {
    KneeModel six(loadModelSpec(kDir + "lower_limb.toml"));
    six.holdMobilizer("pelvis");
    six.holdMobilizer("femur");
    const KinematicKneeTable t = loadKinematicKneeTable(kDir + "kinematic_knee.csv");
    AccelerationCapacity cap(six, t);
    SimTK::State s = six.system().getDefaultState();
    setPosture(six, s, t, 6);
    const SimTK::UIndex knee = six.tibiofemoral().getFirstUIndex(s);
    const std::vector<SimTK::UIndex> tracked = {SimTK::UIndex(knee + TibiofemoralJoint::Extension),
                                                six.body("femur").getFirstUIndex(s),
                                                six.body("talus").getFirstUIndex(s)};
    using Mode = AccelerationCapacity::Mode;
    auto check = [&](const SimTK::State& st, const char* what) {
        for (Mode mode : {Mode::Plain, Mode::KneeConstrained, Mode::KneeCoupled}) {
            SimTK::Matrix fast, ref;
            cap.compute(st, tracked, mode, fast);
            cap.computeReference(st, tracked, mode, ref);
            char label[96];
            std::snprintf(label, sizeof label, "%s, mode %d", what, int(mode));
            expectSameCapacities(fast, ref, label);
        }
    };
    check(s, "pelvis and hip held");
    // The holds are the constraints enabled by default: free them in s.
    for (SimTK::ConstraintIndex c(0); c < six.matter().getNumConstraints(); ++c)
        if (!six.matter().getConstraint(c).isDisabled(s)) six.matter().getConstraint(c).disable(s);
    six.system().realize(s, SimTK::Stage::Velocity);
    check(s, "nothing held");
    six.body("talus").lock(s, SimTK::Motion::Velocity);
    six.system().realize(s, SimTK::Stage::Velocity);
    check(s, "ankle locked");

    // The tibia held as well: with the knee constraints its five secondary
    // speeds are held twice (W singular), which Simbody solves in the
    // least-squares sense and the dense path by zero pivots.
    KneeModel held(loadModelSpec(kDir + "lower_limb.toml"));
    for (const char* b : {"pelvis", "femur", "tibia"}) held.holdMobilizer(b);
    AccelerationCapacity capHeld(held, t);
    SimTK::State h = held.system().getDefaultState();
    setPosture(held, h, t, 6);
    const std::vector<SimTK::UIndex> trackedHeld = {held.patellofemoral().getFirstUIndex(h),
                                                    held.body("talus").getFirstUIndex(h)};
    for (Mode mode : {Mode::Plain, Mode::KneeConstrained, Mode::KneeCoupled}) {
        SimTK::Matrix fast, ref;
        capHeld.compute(h, trackedHeld, mode, fast);
        capHeld.computeReference(h, trackedHeld, mode, ref);
        char label[96];
        std::snprintf(label, sizeof label, "tibia held too (redundant), mode %d", int(mode));
        expectSameCapacities(fast, ref, label);
    }
}

// Heap allocations, counted while g_countAllocations is set
// (support/AllocationCounter.h: at malloc, or through ASan's hooks).
namespace {
std::atomic<bool>& g_countAllocations = kneesim_test::gCountAllocations;
std::atomic<long>& g_allocations = kneesim_test::gAllocations;
}  // namespace

// compute() itself allocates nothing once its workspaces are sized: every heap
// allocation left in a call is inside the Simbody 3.7 operators it uses
// (realizing its State copy, calcMInv, calcG, multiplyBySystemJacobian), which
// allocate temporaries internally. Checked by counting both on the same state.
TEST(AccelerationCapacity, ComputeAllocatesOnlyInsideSimbodysOperators) {
    KneeModel six(loadModelSpec(kDir + "lower_limb.toml"));
    six.holdMobilizer("pelvis");
    six.holdMobilizer("femur");
    const KinematicKneeTable t = loadKinematicKneeTable(kDir + "kinematic_knee.csv");
    AccelerationCapacity cap(six, t);
    const SimTK::SimbodyMatterSubsystem& matter = six.matter();
    SimTK::State s = six.system().getDefaultState();
    setPosture(six, s, t, 6);
    const std::vector<SimTK::UIndex> tracked = {SimTK::UIndex(int(six.extensionQ(s))),
                                                six.body("talus").getFirstUIndex(s)};
    using Mode = AccelerationCapacity::Mode;
    for (Mode mode : {Mode::Plain, Mode::KneeConstrained, Mode::KneeCoupled}) {
        SimTK::Matrix c;
        cap.compute(s, tracked, mode, c);  // sizes the workspaces and the mode's State copy
        // The same Simbody work on a State like the one compute() will use.
        SimTK::State x = s;
        six.setKinematicKneeConstraintsEnabled(x, mode == Mode::KneeConstrained);
        for (const SimTK::Constraint& k : cap.kneeCouplingConstraints()) {
            if (mode == Mode::KneeCoupled)
                k.enable(x);
            else
                k.disable(x);
        }
        six.system().realize(x, SimTK::Stage::Velocity);
        // A new window: the posture moves on (the caller's integrator advanced it
        // and, as CMC does, realized it through Dynamics).
        s.updQ()[six.extensionQ(s)] -= 0.01;
        six.system().realize(s, SimTK::Stage::Dynamics);
        SimTK::State& y = mode == Mode::Plain ? s : x;
        if (mode != Mode::Plain) {
            x.setTime(s.getTime());
            x.updQ() = s.getQ();
            x.updU() = s.getU();
        }
        SimTK::State sBefore = s;  // Plain: compute() sees s as it is now
        SimTK::Matrix mInv, g;
        SimTK::Vector u(s.getNU(), 1.0);
        SimTK::Vector_<SimTK::SpatialVec> ju;
        {  // size the outputs, as compute()'s workspaces are after its first call
            SimTK::State z = y;
            six.system().realize(z, SimTK::Stage::Velocity);
            matter.calcMInv(z, mInv);
            matter.calcG(z, g);
            matter.multiplyBySystemJacobian(z, u, ju);
        }
        g_allocations = 0;
        g_countAllocations = true;
        six.system().realize(y, SimTK::Stage::Velocity);
        matter.calcMInv(y, mInv);
        matter.calcG(y, g);
        for (size_t k = 0; k < tracked.size(); ++k) matter.multiplyBySystemJacobian(y, u, ju);
        g_countAllocations = false;
        const long simbody = g_allocations.load();
        if (mode == Mode::Plain) s = sBefore;  // compute() must meet s as y was before the count
        six.system().realize(s, SimTK::Stage::Dynamics);
        g_allocations = 0;
        g_countAllocations = true;
        cap.compute(s, tracked, mode, c);
        g_countAllocations = false;
        const long all = g_allocations.load();
        std::printf(
            "mode %d: %ld heap allocations per compute() after the first call, %ld of them inside the "
            "Simbody operators\n",
            int(mode), all, simbody);
        EXPECT_EQ(all, simbody) << "mode " << int(mode);
        g_allocations = 0;
        g_countAllocations = true;
        cap.computeReference(s, tracked, mode, c);
        g_countAllocations = false;
        std::printf("mode %d: %ld heap allocations per computeReference() (State copy, 45 calcAcceleration)\n",
                    int(mode), g_allocations.load());
    }
}
