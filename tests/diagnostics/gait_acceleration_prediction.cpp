// gait_acceleration_prediction: where does CMC's predicted knee acceleration
// part from the delivered one (gait loading response)? At every window of the gait study
// (runGaitKnee, as kneesim-gait runs it) it splits the knee's acceleration
// a = B + C F into the baseline B (everything but the muscles: gravity,
// velocity terms, GRF, prescribed motions, the window's reserve) and the
// muscles' part C F (SimbodyMatterSubsystem::calcAcceleration with the tendon
// forces alone minus the velocity-only response), at the window's start state
// s0 (time t, and its time moved to t + T as MuscleCmc::linearize does with
// loads at the window end) and at its end state s1, and prints, in the user's
// sign (rad/s^2): desired, a(s0), a(s1), the window's mean 2 (q1 - q0 - u0 T) /
// T^2, B(s0,t), B(s0,t+T), B(s1), C(s0) F1, C(s1) F1.
// With a 6-dof knee the free model's instantaneous knee acceleration swings by
// hundreds of rad/s^2 within a window (stiff secondary coordinates), and CMC
// linearizes the constrained model (KneeModel's kinematic-knee constraints:
// secondary speeds held, patellar tendon a rod), so the same split is printed
// for that constrained model too (suffix _c): ac_s1 = Bc_s1 + CcF1_s1 is the
// end acceleration the window's linearization predicts the muscles' forces F1
// give, pred_c = Bc_s0_tT + CcFdes_s0 must equal `desired` (the optimization's
// equality; a check of this split), and CcF1_s0 - CcFdes_s0 is the forces'
// delivery miss. Columns q_ext_s0.. / qd_ext_s0.. are the knee's flexion,
// secondary and patellar coordinates and their rates at s0 (rad, m, /s).
// Then candidate poses for the linearization (MuscleCmcSettings::kneePose):
// Bc_speeds, the constrained baseline at s0 moved as the window asks (tracked
// coordinates to second order, the others at their speeds), and the patellar
// tendon's tension at s0, s1 and that pose; Bc_rX_tY_pZ the same pose with the
// knee's rotations (adduction, internal rotation), translations and patella
// held (H), at speeds (S) or moved along the passive path by the flexion
// increment (P), Bc_path / Bc_hold all P / all H; Bc_kneeHeld every coordinate
// but the knee's moved, Bc_kneeHeldFlexMoved with flexion moved too; Bc_eq
// the free knee coordinates in quasi-static equilibrium at that pose
// (solveStaticEquilibrium; iterations, ms, residual) and Bc_eqOffset their
// start plus the equilibrium's change. |Bc_s1 - Bc_candidate| says how well a
// pose predicts the end's baseline (figures in docs/investigations/cmc_linearization_pose.md).
// A diagnostic, not a study. Usage:
//   gait_acceleration_prediction [STUDY] [KNEE] [CYCLE_FRACTION] [CAPACITY]
// (CAPACITY replaces the knee's capacity mode: constrained, coupled, plain).
#include "kneesim/GaitStudy.h"
#include "kneesim/LigamentSet.h"
#include "kneesim/StaticEquilibrium.h"
#include "kneesim/MusclePath.h"
#include "kneesim/ThelenMuscle.h"

#include <chrono>
#include <cstdio>
#include <exception>
#include <optional>
#include <string>
#include <vector>

using namespace kneesim;

namespace {

// The knee mobility's response to the tendon forces `tension_N` (per muscle)
// applied on s's geometry (honouring s's enabled constraints).
double muscleResponse(const KneeModel& model, const SimTK::State& s, const std::vector<double>& tension_N,
                      SimTK::UIndex u) {
    const SimTK::SimbodyMatterSubsystem& matter = model.matter();
    model.system().realize(s, SimTK::Stage::Dynamics);
    SimTK::Vector_<SimTK::SpatialVec> F(matter.getNumBodies(), SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0))), A_GB;
    SimTK::Vector f(s.getNU(), 0.0), udot, udot0;
    matter.calcAcceleration(s, f, F, udot0, A_GB);
    for (int m = 0; m < model.getNumMuscles(); ++m) model.muscle(m).getPath().applyTension(matter, s, tension_N[m], F);
    matter.calcAcceleration(s, f, F, udot, A_GB);
    return udot[u] - udot0[u];
}

std::vector<double> tendonForces(const KneeModel& model, const SimTK::State& s) {
    model.system().realize(s, SimTK::Stage::Dynamics);
    std::vector<double> f(model.getNumMuscles());
    for (int m = 0; m < model.getNumMuscles(); ++m) f[m] = model.muscle(m).getTendonForce(s);
    return f;
}

double acceleration(const KneeModel& model, const SimTK::State& s, SimTK::UIndex u) {
    model.system().realize(s, SimTK::Stage::Acceleration);
    return s.getUDot()[u];
}

SimTK::State constrained(const KneeModel& model, const SimTK::State& s) {
    SimTK::State c = s;
    model.setKinematicKneeConstraintsEnabled(c, true);
    return c;
}

int run(int argc, char** argv) {
    const std::string studyFile = argc > 1 && *argv[1] ? argv[1] : defaultGaitStudyFile();
    const std::string knee = argc > 2 ? argv[2] : "kinematic";
    GaitStudy st = loadGaitStudy(studyFile);
    st.cycleFraction = argc > 3 ? std::stod(argv[3]) : 0.2;
    if (argc > 4)
        for (GaitKnee& k : st.knees)
            if (k.name == knee) k.capacity = argv[4];
    const KinematicKneeTable table = loadKinematicKneeTable(st.passivePathFile);
    std::vector<NaturalCubicSpline> path;
    for (const std::vector<double>* col :
         {&table.adduction_rad, &table.internalRotation_rad, &table.tz_m, &table.tx_m, &table.ty_m, &table.patellaTy_m})
        path.push_back(kinematicKneeSplineOfExtension(table.flexion_rad, *col));
    const double heelStrike_s = findStudyGaitCycle(st).start_s, cycle_s = findStudyGaitCycle(st).duration_s();
    std::optional<SimTK::State> previous;  // the last window's end: this window's start
    GaitProgress p;
    p.every = 1;
    bool header = false;
    p.report = [&](const KneeModel& model, const SimTK::State& s1, const MuscleCmcWindow& w, double) {
        const bool sixDof = model.hasTibiofemoralJoint() && model.hasKinematicKneeConstraints();
        if (!header) {
            std::printf(
                "time_s,percent,desired,a_s0,a_s1,mean,B_s0_t,B_s0_tT,B_s1,CF1_s0,CF1_s1,B_q1u0,B_q0u1,"
                "reserve_Nm");
            if (sixDof)
                std::printf(
                    ",pred_c,ac_s1,Bc_s0_tT,Bc_s1,CcFdes_s0,CcF1_s0,CcF1_s1,Bc_q1u0,q_ext_s0,q_add_s0,q_"
                    "int_s0,q_tz_s0,q_tx_s0,q_ty_s0,q_pat_s0,qd_ext_s0,qd_add_s0,qd_int_s0,qd_tz_s0,qd_tx_s0,qd_ty_s0,"
                    "qd_pat_s0,Bc_speeds,pt_N_s0,pt_N_s1,pt_N_speeds,Bc_rS_tH_pS,Bc_rS_tP_pS,Bc_rH_tP_pP,Bc_path,Bc_"
                    "hold,Bc_rS_tS_pP,Bc_rP_tS_pS,Bc_kneeHeld,Bc_kneeHeldFlexMoved,Bc_eq,Bc_eqOffset,eq_iter,eq_ms,eq_"
                    "res");
            std::printf("\n");
            header = true;
        }
        const KneeModel::Coordinate& c = model.findCoordinate("knee_flexion");
        const SimTK::UIndex u = model.uIndex(s1, c);
        if (previous && s1.getTime() > previous->getTime() + 1e-9) {
            const double T = s1.getTime() - previous->getTime();
            // s0 with this window's discrete settings (excitations, reserves).
            SimTK::State s0 = s1, s0T = s1;
            for (SimTK::State* x : {&s0, &s0T}) {
                x->setTime(previous->getTime());
                x->updQ() = previous->getQ();
                x->updU() = previous->getU();
                x->updZ() = previous->getZ();
            }
            s0T.setTime(previous->getTime() + T);
            const std::vector<double> F0 = tendonForces(model, s0), F0T = tendonForces(model, s0T),
                                      F1 = tendonForces(model, s1);
            const double a0 = acceleration(model, s0, u), a0T = acceleration(model, s0T, u);
            const double a1 = acceleration(model, s1, u);
            const double cf0 = muscleResponse(model, s0, F0, u), cf0T = muscleResponse(model, s0T, F0T, u);
            const double cf1 = muscleResponse(model, s1, F1, u), cf10 = muscleResponse(model, s0, F1, u);
            // The end's pose with the start's speeds, and the reverse.
            SimTK::State q1u0 = s0T, q0u1 = s0T;
            q1u0.updQ() = s1.getQ();
            q0u1.updU() = s1.getU();
            const std::vector<double> Fq1 = tendonForces(model, q1u0), Fu1 = tendonForces(model, q0u1);
            const double bq = acceleration(model, q1u0, u) - muscleResponse(model, q1u0, Fq1, u);
            const double bu = acceleration(model, q0u1, u) - muscleResponse(model, q0u1, Fu1, u);
            const int qi = model.qIndex(s1, c);
            const double mean = 2 * (s1.getQ()[qi] - s0.getQ()[qi] - s0.getQDot()[qi] * T) / (T * T);
            const double g = c.sign;
            std::printf("%.4f,%.1f,%.1f,%.1f,%.1f,%.1f,%.1f,%.1f,%.1f,%.1f,%.1f,%.1f,%.1f,%.2f", previous->getTime(),
                        100 * (previous->getTime() - heelStrike_s) / cycle_s, w.desiredAcceleration[1], g * a0, g * a1,
                        g * mean, g * (a0 - cf0), g * (a0T - cf0T), g * (a1 - cf1), g * cf10, g * cf1, g * bq, g * bu,
                        w.reserve[1]);
            if (sixDof) {
                const SimTK::State c0T = constrained(model, s0T), c1 = constrained(model, s1),
                                   cq1u0 = constrained(model, q1u0);
                const double ac0T = acceleration(model, c0T, u), ac1 = acceleration(model, c1, u);
                const double bc0T = ac0T - muscleResponse(model, c0T, F0T, u);
                const double bc1 = ac1 - muscleResponse(model, c1, F1, u);
                const double ccDes = muscleResponse(model, c0T, w.desiredForce_N, u);
                const double cc10 = muscleResponse(model, c0T, F1, u), cc11 = muscleResponse(model, c1, F1, u);
                const double bcq = acceleration(model, cq1u0, u) - muscleResponse(model, cq1u0, Fq1, u);
                std::printf(",%.1f,%.1f,%.1f,%.1f,%.1f,%.1f,%.1f,%.1f", g * (bc0T + ccDes), g * ac1, g * bc0T, g * bc1,
                            g * ccDes, g * cc10, g * cc11, g * bcq);
                const int first = model.tibiofemoral().getFirstQIndex(s0);
                for (int i = 0; i < 6; ++i) std::printf(",%.6f", s0.getQ()[first + i]);
                const int pat = model.hasPatellofemoralJoint() ? model.patellofemoral().getFirstQIndex(s0) : -1;
                std::printf(",%.6f", pat >= 0 ? s0.getQ()[pat] : 0.0);
                model.system().realize(s0, SimTK::Stage::Velocity);
                for (int i = 0; i < 6; ++i) std::printf(",%.6f", s0.getQDot()[first + i]);
                std::printf(",%.6f", pat >= 0 ? s0.getQDot()[pat] : 0.0);
                // The pose the window would ask for with every free coordinate at
                // its speed (MuscleCmcSettings::KneePose::Speeds) and its baseline.
                SimTK::State ps = s0T;
                ps.updQ() += T * s0.getQDot();
                for (size_t k = 0; k < st.tracked.size(); ++k) {
                    const KneeModel::Coordinate& ck = model.findCoordinate(st.tracked[k].coordinate);
                    ps.updQ()[model.qIndex(ps, ck)] += 0.5 * T * T * ck.sign * w.desiredAcceleration[k];
                }
                const SimTK::State cps = constrained(model, ps);
                const std::vector<double> Fps = tendonForces(model, ps);
                const double bps = acceleration(model, cps, u) - muscleResponse(model, cps, Fps, u);
                const LigamentSet& lig = *model.ligaments();
                const int ptb = lig.findBundle(model.patellarTendonBundles().front());
                double pt[3];
                const SimTK::State* pts[3] = {&s0, &s1, &ps};
                for (int i = 0; i < 3; ++i) {
                    model.system().realize(*pts[i], SimTK::Stage::Dynamics);
                    pt[i] = lig.getTension(*pts[i], ptb);
                }
                std::printf(",%.1f,%.1f,%.1f,%.1f", g * bps, pt[0], pt[1], pt[2]);
                // Other poses of the free knee coordinates, from ps (all at speeds):
                // per group (rotations: adduction, internal rotation; translations
                // tz, tx, ty; patella) held (H), at speeds (S) or moved along the
                // passive path by the flexion increment (P).
                const int qe = first + 0;
                const double qe0 = s0.getQ()[qe], qe1 = ps.getQ()[qe];
                auto poseB = [&](char rot, char tr, char pa) {
                    SimTK::State x = ps;
                    const int idx[6] = {first + 1, first + 2, first + 3, first + 4, first + 5, pat};
                    const char mode[6] = {rot, rot, tr, tr, tr, pa};
                    for (int i = 0; i < 6; ++i) {
                        if (idx[i] < 0) continue;
                        if (mode[i] == 'H') x.updQ()[idx[i]] = s0.getQ()[idx[i]];
                        if (mode[i] == 'P')
                            x.updQ()[idx[i]] = s0.getQ()[idx[i]] + path[i].value(qe1) - path[i].value(qe0);
                    }
                    const SimTK::State cx = constrained(model, x);
                    const std::vector<double> Fx = tendonForces(model, x);
                    return g * (acceleration(model, cx, u) - muscleResponse(model, cx, Fx, u));
                };
                std::printf(",%.1f,%.1f,%.1f,%.1f,%.1f,%.1f,%.1f", poseB('S', 'H', 'S'), poseB('S', 'P', 'S'),
                            poseB('H', 'P', 'P'), poseB('P', 'P', 'P'), poseB('H', 'H', 'H'), poseB('S', 'S', 'P'),
                            poseB('P', 'S', 'S'));
                // Everything but the knee moved: flexion, the free knee coordinates
                // and the patella at the start; then the same with flexion at its
                // predicted value.
                for (bool flexMoved : {false, true}) {
                    SimTK::State x = ps;
                    for (int i = flexMoved ? 1 : 0; i < 6; ++i) x.updQ()[first + i] = s0.getQ()[first + i];
                    if (pat >= 0) x.updQ()[pat] = s0.getQ()[pat];
                    const SimTK::State cx = constrained(model, x);
                    const std::vector<double> Fx = tendonForces(model, x);
                    std::printf(",%.1f", g * (acceleration(model, cx, u) - muscleResponse(model, cx, Fx, u)));
                }
                // The free knee coordinates in quasi-static equilibrium at the
                // predicted pose (muscles at their fiber states), absolutely and
                // as an offset: q0 + eq(ps) - eq(s0).
                {
                    EquilibriumOptions eo;
                    eo.maxStepPerQ = model.secondaryKneeMaxSteps();
                    eo.maxIterations = 30;
                    const std::vector<SimTK::QIndex> free = model.secondaryKneeQs(ps);
                    SimTK::State e1 = ps, e0 = s0T;
                    const auto c0 = std::chrono::steady_clock::now();
                    const EquilibriumResult r1 = solveStaticEquilibrium(model.system(), e1, free, eo);
                    const double ms =
                        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - c0).count();
                    solveStaticEquilibrium(model.system(), e0, free, eo);
                    SimTK::State x = ps, xo = ps;
                    for (SimTK::QIndex q : free) {
                        x.updQ()[q] = e1.getQ()[q];
                        xo.updQ()[q] = s0.getQ()[q] + e1.getQ()[q] - e0.getQ()[q];
                    }
                    for (SimTK::State* y : {&x, &xo}) {
                        const SimTK::State cx = constrained(model, *y);
                        const std::vector<double> Fx = tendonForces(model, *y);
                        std::printf(",%.1f", g * (acceleration(model, cx, u) - muscleResponse(model, cx, Fx, u)));
                    }
                    std::printf(",%d,%.2f,%.3g", r1.iterations, ms, r1.residual);
                }
            }
            std::printf("\n");
        }
        previous = s1;
    };
    const GaitKneeResult r = runGaitKnee(st, knee, {}, p);
    return r.outcome.failed ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        return run(argc, argv);
    } catch (const std::exception& e) {  // InputError names the file and field
        std::fprintf(stderr, "gait_acceleration_prediction: %s\n", e.what());
        return 2;
    }
}
