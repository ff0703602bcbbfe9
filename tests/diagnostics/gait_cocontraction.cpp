// gait_cocontraction: what makes CMC's static optimization co-contract in the
// intact knee's loading response (findings in
// docs/investigations/gait_loading_response_cocontraction.md)? Runs the kinematic and the intact knee of
// the gait study over the same windows and, at each window's start, rebuilds
// the window's static optimization as MuscleCmc::solveWindow does (capacities
// C, baseline udot0 without muscles and reserves, reserve capacities R, each
// muscle's reachable force line; a 6-dof knee at knee_pose = start, in the
// knee's capacity mode, constrained or coupled; the kinematic knee at the
// window-end pose). The rebuilt problem is solved as a check (rebuilt_* must
// equal cmc_*, the window's own activations) and then re-solved for the
// intact knee with terms swapped: the kinematic knee's baseline (all tracked
// rows, B_all_k, or the knee's row, B_knee_k), capacities (C_k), desired
// accelerations (desired_k); free_*: without the window's history (every
// activation in [floor, 1], the force lines extrapolated), with the knee row's
// baseline less its ligament or contact part (free_B_knee_no*, each part the
// constrained acceleration with that force element disabled). For the
// constrained mode also the capacities with the free knee coordinates in
// quasi-static equilibrium before and after each muscle's tension rises (Cq;
// Ch the same rise with them held, a check on C) and the baseline consistent
// with them (Bq). Per window (CSV on stdout): desired, udot0 and b = desired -
// udot0 per tracked coordinate for both knees (user's sign, rad/s^2), group
// capacities (rad/s^2 per kN shared by the group), group mean activations per
// variant, the knee row's ligament and contact parts, the contact's normal
// force, the contact's and ligaments' generalized force on the extension
// mobility (the held-secondaries motion: the tibia turning about its origin)
// and along the passive path's motion (N m), R(knee, knee); the loading
// response's (0-16 %) means on stderr.
// A diagnostic, not a study. Usage:
//   gait_cocontraction [STUDY] [CYCLE_FRACTION]
// (a study whose intact knee has capacity = "coupled" runs the coupled mode).
#include "kneesim/AccelerationCapacity.h"
#include "kneesim/CartilageContact.h"
#include "kneesim/GaitStudy.h"
#include "kneesim/LigamentSet.h"
#include "kneesim/MuscleDynamicsInversion.h"
#include "kneesim/MusclePath.h"
#include "kneesim/StaticEquilibrium.h"
#include "kneesim/StaticOptimizer.h"
#include "kneesim/ThelenMuscle.h"

#include <cmath>
#include <cstdio>
#include <exception>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

using namespace kneesim;

namespace {

const std::vector<std::pair<std::string, std::vector<std::string>>>& groups() {
    static const std::vector<std::pair<std::string, std::vector<std::string>>> g = {
        {"quad", {"rectus_femoris", "vastus_intermedius", "vastus_lateralis", "vastus_medialis"}},
        {"ham", {"biceps_femoris_long_head", "biceps_femoris_short_head", "semimembranosus", "semitendinosus"}},
        {"gas", {"gastrocnemius_lateral_head", "gastrocnemius_medial_head"}},
        {"ta", {"tibialis_anterior"}},
        {"sol", {"soleus"}},
        {"glut", {"gluteus_maximus_superior", "gluteus_maximus_middle", "gluteus_maximus_inferior"}},
        {"hipflex", {"iliacus", "psoas"}},
    };
    return g;
}

// One window's static optimization as MuscleCmc builds it (activations and
// reserve controls; rows in the mobility's sign).
struct Window {
    double t = 0, percent = 0;
    std::vector<double> desired, udot0, sign;  // tracked: mobility-sign desired, baseline
    SimTK::Matrix C, R;                        // tracked x muscles, tracked x tracked
    // The capacities with the knee's free coordinates (secondary
    // tibiofemoral, patella) in quasi-static equilibrium before and after a
    // small rise of the muscle's tension (Cq), and the same rise with them
    // held at the first equilibrium (Ch, a check on C): constrained knee
    // accelerations per N of the muscle's tendon force change.
    SimTK::Matrix Cq, Ch;
    // The baseline consistent with Cq: the constrained acceleration at that
    // equilibrium minus Cq times the tendon forces there (the muscles' forces
    // taken out together with the knee's passive reaction to them).
    std::vector<double> udot0q;
    std::vector<double> aLo, aHi, active, passive, weight, cmcActivation, minActivation;
    // The knee row's baseline parts (mobility sign): ligaments (patellar
    // tendon included), cartilage contact; the contact's total normal force (N).
    double udot0Ligaments = 0, udot0Contact = 0, contact_N = 0;
    // The contact's and the ligaments' generalized force (N m, mobility sign)
    // on the knee's extension mobility (the held-secondaries motion: the
    // tibia turning about its own origin) and along the passive path's motion
    // (extension with every free coordinate at its path slope).
    double contactHeld_Nm = 0, contactPath_Nm = 0, ligHeld_Nm = 0, ligPath_Nm = 0;
    // Action and reaction of the contact (tibia plateaus, femoral mesh): the
    // pair's net force (N) and net moment about one point (N m), both ~0 for
    // forces that cancel (a check that the element adds no couple of its own).
    double contactPairForce_N = 0, contactPairMoment_Nm = 0;
    std::vector<std::string> names;
};

struct Collector {
    std::map<long, Window> windows;  // key: window start time in microseconds
    std::unique_ptr<AccelerationCapacity> capacity;
    std::optional<SimTK::State> previous;
};

// Generalized force of one force element on every mobility (N or N m): the
// applied forces with it minus without it, at x's state.
SimTK::Vector elementForces(const KneeModel& model, const SimTK::State& x, const SimTK::Force& element) {
    const SimTK::MultibodySystem& sys = model.system();
    auto all = [&](const SimTK::State& y) {
        sys.realize(y, SimTK::Stage::Dynamics);
        SimTK::Vector f;
        model.matter().multiplyBySystemJacobianTranspose(y, sys.getRigidBodyForces(y, SimTK::Stage::Dynamics), f);
        return SimTK::Vector(f + sys.getMobilityForces(y, SimTK::Stage::Dynamics));
    };
    SimTK::State y = x;
    element.disable(y);
    return all(x) - all(y);
}

void collect(const GaitStudy& st, const std::string& knee, double heelStrike_s, double cycle_s, Collector& out,
             const std::vector<NaturalCubicSpline>& path) {
    std::string capacityMode;
    for (const GaitKnee& k : st.knees)
        if (k.name == knee) capacityMode = k.capacity;
    GaitProgress p;
    p.every = 1;
    p.report = [&](const KneeModel& cmodel, const SimTK::State& s1, const MuscleCmcWindow& w, double) {
        KneeModel& model = const_cast<KneeModel&>(cmodel);  // the capacity object needs it; adds nothing new
        if (!out.capacity) out.capacity = std::make_unique<AccelerationCapacity>(model);
        const bool sixDof = model.hasTibiofemoralJoint();
        const bool coupled = sixDof && capacityMode == "coupled";
        if (out.previous && s1.getTime() > out.previous->getTime() + 1e-9) {
            const double t0 = out.previous->getTime(), T = s1.getTime() - t0;
            const int M = model.getNumMuscles(), K = int(st.tracked.size());
            // s0: the window's start with this window's discrete settings.
            SimTK::State s0 = s1;
            s0.setTime(t0);
            s0.updQ() = out.previous->getQ();
            s0.updU() = out.previous->getU();
            s0.updZ() = out.previous->getZ();
            model.system().realize(s0, SimTK::Stage::Velocity);
            Window win;
            win.t = t0;
            win.percent = 100 * (t0 - heelStrike_s) / cycle_s;
            std::vector<KneeModel::Coordinate> coords;
            std::vector<SimTK::UIndex> tracked;
            for (int k = 0; k < K; ++k) {
                coords.push_back(model.findCoordinate(st.tracked[k].coordinate));
                tracked.push_back(model.uIndex(s0, coords.back()));
                win.sign.push_back(coords.back().sign);
                win.desired.push_back(coords.back().sign * w.desiredAcceleration[k]);
            }
            // The window-end pose (every coordinate at its speed, tracked to
            // second order, time t + T): the path accelerations' state, and the
            // linearization's for the kinematic knee.
            SimTK::State ps = s0;
            ps.setTime(t0 + T);
            ps.updQ() += T * s0.getQDot();
            for (int k = 0; k < K; ++k) ps.updQ()[model.qIndex(s0, coords[k])] += 0.5 * T * T * win.desired[k];
            model.system().realize(ps, SimTK::Stage::Position);
            // The 6-dof knee: the start pose at time t + T (knee_pose = start).
            SimTK::State lin = sixDof ? s0 : ps;
            lin.setTime(t0 + T);
            const SimTK::SimbodyMatterSubsystem& matter = model.matter();
            SimTK::State c = lin;
            SimTK::Vector f(c.getNU(), 0.0), uv, ud;
            SimTK::Vector_<SimTK::SpatialVec> F(matter.getNumBodies(),
                                                SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0))),
                A;
            if (coupled) {
                // The passive-path coupling that MuscleCmc's capacity object
                // added last to the model (AccelerationCapacity's table
                // constructor), enabled on the copy; C by direct responses.
                matter.getConstraint(SimTK::ConstraintIndex(matter.getNumConstraints() - 1)).enable(c);
                model.system().realize(c, SimTK::Stage::Dynamics);
                matter.calcAcceleration(c, f, F, uv, A);
                win.C.resize(K, M);
                for (int m = 0; m < M; ++m) {
                    F = SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0));
                    model.muscle(m).getPath().applyTension(matter, c, 1.0, F);
                    matter.calcAcceleration(c, f, F, ud, A);
                    for (int k = 0; k < K; ++k) win.C(k, m) = ud[tracked[k]] - uv[tracked[k]];
                }
                F = SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0));
            } else {
                const AccelerationCapacity::Mode mode =
                    sixDof ? AccelerationCapacity::Mode::KneeConstrained : AccelerationCapacity::Mode::Plain;
                out.capacity->compute(lin, tracked, mode, win.C);
                if (sixDof) model.setKinematicKneeConstraintsEnabled(c, true);
            }
            model.system().realize(c, SimTK::Stage::Acceleration);
            // Reserve capacities on the constrained copy (unit mobility force).
            matter.calcAcceleration(c, f, F, uv, A);
            win.R.resize(K, K);
            for (int j = 0; j < K; ++j) {
                f = 0;
                f[tracked[j]] = 1;
                matter.calcAcceleration(c, f, F, ud, A);
                for (int k = 0; k < K; ++k) win.R(k, j) = ud[tracked[k]] - uv[tracked[k]];
            }
            // udot0: the constrained acceleration minus the muscles' tendon
            // forces and this window's reserves (both in the state).
            for (int k = 0; k < K; ++k) {
                double u = c.getUDot()[tracked[k]];
                for (int m = 0; m < M; ++m) u -= win.C(k, m) * model.muscle(m).getTendonForce(c);
                for (int j = 0; j < K; ++j) u -= win.R(k, j) * coords[j].sign * w.reserve[j];
                win.udot0.push_back(u);
            }
            // The knee row's parts: the constrained acceleration with the
            // ligament set or the contact switched off (Instance-stage change).
            if (sixDof) {
                const double full = c.getUDot()[tracked[1]];
                for (int part = 0; part < 2; ++part) {
                    SimTK::State x = c;
                    if (part == 0) model.ligaments()->disable(x);
                    if (part == 1) model.contact()->disable(x);
                    model.system().realize(x, SimTK::Stage::Acceleration);
                    (part == 0 ? win.udot0Ligaments : win.udot0Contact) = full - x.getUDot()[tracked[1]];
                }
                for (int pl = 0; pl < model.contact()->getNumPlanes(); ++pl)
                    win.contact_N += model.contact()->getNormalForce(c, pl);
                {
                    const SimTK::MobilizedBody& tibia = model.tibiofemoral();
                    const SimTK::MobilizedBody& femur = tibia.getParentMobilizedBody();
                    SimTK::Vec3 Fsum(0), Msum(0);
                    const SimTK::Vec3 pt = tibia.getBodyOriginLocation(c), pf = femur.getBodyOriginLocation(c);
                    for (int pl = 0; pl < model.contact()->getNumPlanes(); ++pl) {
                        const SimTK::SpatialVec ft = model.contact()->getForceOnPlaneBody(c, pl);
                        const SimTK::SpatialVec ff = model.contact()->getForceOnMeshBody(c, pl);
                        Fsum += ft[1] + ff[1];
                        Msum += ft[0] + ff[0] + (pf - pt) % ff[1];  // about the tibia origin
                    }
                    win.contactPairForce_N = Fsum.norm();
                    win.contactPairMoment_Nm = Msum.norm();
                }
                // Along the held and the passive-path motion (free coordinates'
                // mobilities: Bushing u = qdot, the patella's path u = qdot).
                const std::vector<SimTK::QIndex> freeQ = model.secondaryKneeQs(lin);
                const int tq = model.tibiofemoral().getFirstQIndex(lin), tu = model.tibiofemoral().getFirstUIndex(lin);
                const SimTK::UIndex ue(tu);
                const double qe = lin.getQ()[SimTK::QIndex(tq)];
                const SimTK::Vector fc = elementForces(model, lin, *model.contact());
                const SimTK::Vector fl = elementForces(model, lin, *model.ligaments());
                win.contactHeld_Nm = win.contactPath_Nm = fc[ue];
                win.ligHeld_Nm = win.ligPath_Nm = fl[ue];
                for (size_t i = 0; i < freeQ.size() && i < path.size(); ++i) {
                    const int ui = int(freeQ[i]) - tq >= 0 && int(freeQ[i]) - tq < 6
                                       ? tu + int(freeQ[i]) - tq
                                       : model.patellofemoral().getFirstUIndex(lin);
                    const double slope = path[i].derivative(qe, 1);
                    win.contactPath_Nm += slope * fc[ui];
                    win.ligPath_Nm += slope * fl[ui];
                }
            }
            // Condensed capacities (Cq, Ch above). The tension is raised by
            // shortening the fiber 0.2 mm (its tendon stretches), the free
            // knee coordinates re-solved (solveStaticEquilibrium, u = 0).
            win.Cq = win.C;
            win.Ch = win.C;
            if (sixDof && !coupled) {
                EquilibriumOptions eo;
                eo.maxStepPerQ = model.secondaryKneeMaxSteps();
                eo.maxIterations = 60;
                eo.forceTolerance = 1e-3;
                const std::vector<SimTK::QIndex> freeQ = model.secondaryKneeQs(lin);
                auto constrainedAcc = [&](const SimTK::State& e, std::vector<double>& a) {
                    SimTK::State x = e;
                    model.setKinematicKneeConstraintsEnabled(x, true);
                    model.system().realize(x, SimTK::Stage::Acceleration);
                    a.resize(size_t(K));
                    for (int k = 0; k < K; ++k) a[size_t(k)] = x.getUDot()[tracked[k]];
                };
                SimTK::State e0 = lin;
                solveStaticEquilibrium(model.system(), e0, freeQ, eo);
                std::vector<double> a0, a1, ah;
                constrainedAcc(e0, a0);
                std::vector<double> Fe0(static_cast<size_t>(M));
                model.system().realize(e0, SimTK::Stage::Position);
                for (int m = 0; m < M; ++m) Fe0[size_t(m)] = model.muscle(m).getTendonForce(e0);
                for (int m = 0; m < M; ++m) {
                    const ThelenMuscle& mus = model.muscle(m);
                    model.system().realize(e0, SimTK::Stage::Position);
                    const double F0 = mus.getTendonForce(e0);
                    SimTK::State e1 = e0;
                    mus.setFiberLength(e1, mus.getFiberLength(e0) - 2e-4);
                    model.system().realize(e1, SimTK::Stage::Position);
                    const double dFh = mus.getTendonForce(e1) - F0;
                    if (dFh < 1.0) continue;  // a slack tendon: keep C
                    constrainedAcc(e1, ah);
                    solveStaticEquilibrium(model.system(), e1, freeQ, eo);
                    model.system().realize(e1, SimTK::Stage::Position);
                    const double dF = mus.getTendonForce(e1) - F0;
                    constrainedAcc(e1, a1);
                    for (int k = 0; k < K; ++k) {
                        win.Ch(k, m) = (ah[size_t(k)] - a0[size_t(k)]) / dFh;
                        win.Cq(k, m) = (a1[size_t(k)] - a0[size_t(k)]) / dF;
                    }
                }
                win.udot0q = a0;
                for (int k = 0; k < K; ++k) {
                    for (int m = 0; m < M; ++m) win.udot0q[size_t(k)] -= win.Cq(k, m) * Fe0[size_t(m)];
                    for (int j = 0; j < K; ++j) win.udot0q[size_t(k)] -= win.R(k, j) * coords[j].sign * w.reserve[j];
                }
            }
            // Each muscle's force line over the window (MuscleCmc step 3).
            double meanVolume = 0;
            for (int m = 0; m < M; ++m) {
                const ThelenMuscle& mus = model.muscle(m);
                const ThelenMuscleParams& prm = mus.getParams();
                const double L1 = mus.getPathLength(ps);
                const MuscleWindowStart start{
                    mus.getActivation(s0), mus.getFiberLength(s0), mus.getPathLength(s0), mus.getLengtheningSpeed(s0),
                    2 * (L1 - mus.getPathLength(s0) - mus.getLengtheningSpeed(s0) * T) / (T * T)};
                const double aLo = meanActivationForExcitation(start.activation, prm.minimumActivation, T, prm);
                const double aHi = meanActivationForExcitation(start.activation, 1.0, T, prm);
                const ReachableForces reach = reachableTendonForces(start, T, prm);
                win.active.push_back((reach.max_N - reach.min_N) / (aHi - aLo));
                win.passive.push_back(reach.min_N - aLo * win.active.back());
                win.aLo.push_back(aLo);
                win.aHi.push_back(aHi);
                win.weight.push_back(prm.maxIsometricForce_N * prm.optimalFiberLength_m);
                meanVolume += win.weight.back() / M;
                win.names.push_back(prm.name);
                win.cmcActivation.push_back(w.optimalActivation[m]);
                win.minActivation.push_back(prm.minimumActivation);
            }
            for (double& x : win.weight) x /= meanVolume;
            out.windows[std::lround(t0 * 1e6)] = std::move(win);
        }
        out.previous = s1;
    };
    runGaitKnee(st, knee, {}, p);
}

// Solve the window's problem with the given terms (the study's activation-
// change cost is 0: gait.toml; reserves as its MuscleCmcSettings).
std::vector<double> solve(StaticOptimizer& opt, const MuscleCmcSettings& set, const Window& w,
                          const std::vector<double>& desired, const std::vector<double>& udot0, const SimTK::Matrix& C,
                          double reserveOptimalForce, bool* ok, bool noHistory = false) {
    const int M = int(w.aLo.size()), K = int(desired.size()), n = M + K;
    StaticOptimizationProblem p;
    p.n = n;
    p.m = K;
    p.weight = w.weight;
    // noHistory: activations anywhere in [floor, 1] (the force lines
    // extrapolated), i.e. the window's problem without its start's activations.
    p.lower = noHistory ? w.minActivation : w.aLo;
    p.upper = noHistory ? std::vector<double>(size_t(M), 1.0) : w.aHi;
    for (int k = 0; k < K; ++k) {
        p.weight.push_back(set.reserveWeight);
        p.lower.push_back(-set.reserveControlBound);
        p.upper.push_back(set.reserveControlBound);
    }
    p.A.assign(size_t(K) * n, 0.0);
    p.b.assign(K, 0.0);
    for (int k = 0; k < K; ++k) {
        double b = desired[k] - udot0[k];
        for (int m = 0; m < M; ++m) {
            p.A[size_t(k) * n + m] = C(k, m) * w.active[m];
            b -= C(k, m) * w.passive[m];
        }
        for (int j = 0; j < K; ++j) p.A[size_t(k) * n + M + j] = w.R(k, j) * reserveOptimalForce;
        p.b[k] = b;
    }
    const StaticOptimizationResult r = opt.solve(p);
    *ok = r.success;
    return r.x;
}

double groupMean(const Window& w, const std::vector<double>& a, const std::vector<std::string>& members) {
    double s = 0;
    int n = 0;
    for (size_t m = 0; m < w.names.size(); ++m)
        for (const std::string& g : members)
            if (w.names[m] == g) s += a[m], ++n;
    return n ? s / n : NAN;
}

// The group's capacity on tracked row k: rad/s^2 per kN of tension shared
// equally by its members (user's sign: flexion / dorsiflexion positive).
double groupCapacity(const Window& w, int k, const std::vector<std::string>& members,
                     const SimTK::Matrix* C = nullptr) {
    if (!C) C = &w.C;
    double s = 0;
    int n = 0;
    for (size_t m = 0; m < w.names.size(); ++m)
        for (const std::string& g : members)
            if (w.names[m] == g) s += (*C)(k, int(m)), ++n;
    return n ? 1000 * w.sign[k] * s / n : NAN;
}

int run(int argc, char** argv) {
    const std::string studyFile = argc > 1 && *argv[1] ? argv[1] : defaultGaitStudyFile();
    GaitStudy st = loadGaitStudy(studyFile);
    st.cycleFraction = argc > 2 ? std::stod(argv[2]) : 0.16;
    const GaitCycle cycle = findStudyGaitCycle(st);
    const KinematicKneeTable table = loadKinematicKneeTable(st.passivePathFile);
    std::vector<NaturalCubicSpline> path;  // secondaryKneeQs' order
    for (const std::vector<double>* col :
         {&table.adduction_rad, &table.internalRotation_rad, &table.tz_m, &table.tx_m, &table.ty_m, &table.patellaTy_m})
        path.push_back(kinematicKneeSplineOfExtension(table.flexion_rad, *col));
    Collector kin, intact;
    collect(st, "kinematic", cycle.start_s, cycle.duration_s(), kin, path);
    collect(st, "intact", cycle.start_s, cycle.duration_s(), intact, path);
    if (st.settings.activationChangeTime_s != 0)
        throw std::runtime_error("the rebuilt problem has no activation-change cost; the study's is " +
                                 std::to_string(st.settings.activationChangeTime_s) + " s");
    const double reserveF = st.reserveOptimalForce_Nm;
    const int K = int(st.tracked.size());
    const std::vector<std::string> variants = {"cmc_i",
                                               "rebuilt_i",
                                               "cmc_k",
                                               "rebuilt_k",
                                               "B_all_k",
                                               "B_knee_k",
                                               "C_k",
                                               "desired_k",
                                               "B_and_C_k",
                                               "free_i",
                                               "free_k",
                                               "free_B_knee_k",
                                               "free_B_knee_noLig",
                                               "free_B_knee_noContact",
                                               "free_B_knee_noBoth",
                                               "Cq_i",
                                               "free_Cq_i",
                                               "Bq_Cq_i",
                                               "free_Bq_Cq_i"};
    std::printf("time_s,percent");
    for (int k = 0; k < K; ++k) std::printf(",des_k_%d,des_i_%d,udot0_k_%d,udot0_i_%d,b_k_%d,b_i_%d", k, k, k, k, k, k);
    for (const auto& [g, _] : groups())
        for (int k = 0; k < K; ++k) std::printf(",cap_%s_%d_k,cap_%s_%d_i", g.c_str(), k, g.c_str(), k);
    for (const std::string& v : variants)
        for (const auto& [g, _] : groups()) std::printf(",%s_%s", v.c_str(), g.c_str());
    std::printf(
        ",udot0_lig_i,udot0_contact_i,contact_N_i,contact_held_Nm,contact_path_Nm,lig_held_Nm,lig_path_Nm,R_knee,"
        "contact_pair_N,contact_pair_Nm");
    for (const auto& [g, _] : groups())
        for (int k = 0; k < K; ++k) std::printf(",capq_%s_%d_i,caph_%s_%d_i", g.c_str(), k, g.c_str(), k);
    std::printf(",udot0q_knee_i,ok\n");
    StaticOptimizer opt;
    std::map<std::string, std::map<std::string, double>> sum;
    int count = 0;
    for (const auto& [key, wi] : intact.windows) {
        const auto it = kin.windows.find(key);
        if (it == kin.windows.end()) continue;
        const Window& wk = it->second;
        // b: the desired minus the baseline (the muscles' and reserves' share), user's sign.
        std::printf("%.4f,%.1f", wi.t, wi.percent);
        for (int k = 0; k < K; ++k)
            std::printf(",%.1f,%.1f,%.1f,%.1f,%.1f,%.1f", wk.sign[k] * wk.desired[k], wi.sign[k] * wi.desired[k],
                        wk.sign[k] * wk.udot0[k], wi.sign[k] * wi.udot0[k], wk.sign[k] * (wk.desired[k] - wk.udot0[k]),
                        wi.sign[k] * (wi.desired[k] - wi.udot0[k]));
        for (const auto& [g, members] : groups())
            for (int k = 0; k < K; ++k)
                std::printf(",%.1f,%.1f", groupCapacity(wk, k, members), groupCapacity(wi, k, members));
        std::vector<double> udKnee = wi.udot0;
        udKnee[1] = wk.udot0[1];  // tracked order: hip, knee, ankle (gait.toml)
        std::vector<double> noLig = wi.udot0, noCon = wi.udot0, noBoth = wi.udot0;
        noLig[1] -= wi.udot0Ligaments;
        noCon[1] -= wi.udot0Contact;
        noBoth[1] -= wi.udot0Ligaments + wi.udot0Contact;
        const std::vector<double> bq = wi.udot0q.empty() ? wi.udot0 : wi.udot0q;
        bool ok[17];
        const std::vector<std::vector<double>> sol = {
            wi.cmcActivation,
            solve(opt, st.settings, wi, wi.desired, wi.udot0, wi.C, reserveF, &ok[0]),
            wk.cmcActivation,
            solve(opt, st.settings, wk, wk.desired, wk.udot0, wk.C, reserveF, &ok[1]),
            solve(opt, st.settings, wi, wi.desired, wk.udot0, wi.C, reserveF, &ok[2]),
            solve(opt, st.settings, wi, wi.desired, udKnee, wi.C, reserveF, &ok[3]),
            solve(opt, st.settings, wi, wi.desired, wi.udot0, wk.C, reserveF, &ok[4]),
            solve(opt, st.settings, wi, wk.desired, wi.udot0, wi.C, reserveF, &ok[5]),
            solve(opt, st.settings, wi, wi.desired, wk.udot0, wk.C, reserveF, &ok[6]),
            solve(opt, st.settings, wi, wi.desired, wi.udot0, wi.C, reserveF, &ok[7], true),
            solve(opt, st.settings, wk, wk.desired, wk.udot0, wk.C, reserveF, &ok[8], true),
            solve(opt, st.settings, wi, wi.desired, udKnee, wi.C, reserveF, &ok[9], true),
            solve(opt, st.settings, wi, wi.desired, noLig, wi.C, reserveF, &ok[10], true),
            solve(opt, st.settings, wi, wi.desired, noCon, wi.C, reserveF, &ok[11], true),
            solve(opt, st.settings, wi, wi.desired, noBoth, wi.C, reserveF, &ok[12], true),
            solve(opt, st.settings, wi, wi.desired, wi.udot0, wi.Cq, reserveF, &ok[13]),
            solve(opt, st.settings, wi, wi.desired, wi.udot0, wi.Cq, reserveF, &ok[14], true),
            solve(opt, st.settings, wi, wi.desired, bq, wi.Cq, reserveF, &ok[15]),
            solve(opt, st.settings, wi, wi.desired, bq, wi.Cq, reserveF, &ok[16], true),
        };
        if (sol.size() != variants.size()) throw std::logic_error("one name per variant");
        for (size_t v = 0; v < sol.size(); ++v)
            for (const auto& [g, members] : groups()) {
                const double a = groupMean(v == 2 || v == 3 || v == 8 ? wk : wi, sol[v], members);
                std::printf(",%.3f", a);
                if (wi.percent >= 0 && wi.percent < 16) sum[variants[v]][g] += a;
            }
        if (wi.percent >= 0 && wi.percent < 16) ++count;
        std::printf(",%.1f,%.1f,%.0f,%.2f,%.2f,%.2f,%.2f,%.3f", wi.sign[1] * wi.udot0Ligaments,
                    wi.sign[1] * wi.udot0Contact, wi.contact_N, wi.sign[1] * wi.contactHeld_Nm,
                    wi.sign[1] * wi.contactPath_Nm, wi.sign[1] * wi.ligHeld_Nm, wi.sign[1] * wi.ligPath_Nm, wi.R(1, 1));
        std::printf(",%.3g,%.3g", wi.contactPairForce_N, wi.contactPairMoment_Nm);
        for (const auto& [g, members] : groups())
            for (int k = 0; k < K; ++k)
                std::printf(",%.1f,%.1f", groupCapacity(wi, k, members, &wi.Cq), groupCapacity(wi, k, members, &wi.Ch));
        int solved = 0;
        for (bool b : ok) solved += b ? 1 : 0;
        std::printf(",%.1f,%d\n", wi.sign[1] * bq[1], solved);
    }
    std::fprintf(stderr, "loading response (0-16 %%, %d windows): mean group activations\nvariant", count);
    for (const auto& [g, _] : groups()) std::fprintf(stderr, " %s", g.c_str());
    std::fprintf(stderr, "\n");
    for (const std::string& v : variants) {
        std::fprintf(stderr, "%s", v.c_str());
        for (const auto& [g, _] : groups()) std::fprintf(stderr, " %.3f", count ? sum[v][g] / count : NAN);
        std::fprintf(stderr, "\n");
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        return run(argc, argv);
    } catch (const std::exception& e) {  // InputError names the file and field
        std::fprintf(stderr, "gait_cocontraction: %s\n", e.what());
        return 2;
    }
}
