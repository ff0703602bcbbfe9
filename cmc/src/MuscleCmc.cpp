#include "kneesim/MuscleCmc.h"

#include "kneesim/CoordinateRange.h"
#include "kneesim/InputError.h"

#include "kneesim/MuscleDynamicsInversion.h"
#include "kneesim/MusclePath.h"
#include "kneesim/StaticEquilibrium.h"
#include "kneesim/ThelenMuscle.h"
#include "kneesim/WindowIntegration.h"

#include <cmath>
#include <ctime>
#include <utility>

namespace kneesim {

namespace {
// This thread's CPU time: per-run statistics stay right when several runs share
// a process (a batch on threads); process CPU time would sum them all.
double cpuSeconds() {
    timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}
}  // namespace

MuscleCmc::MuscleCmc(KneeModel& model, std::vector<MuscleCmcTarget> targets, MuscleCmcSettings settings)
    : model_(model),
      targets_(std::move(targets)),
      settings_(settings),
      capacity_(settings.passivePath ? AccelerationCapacity(model, *settings.passivePath)
                                     : AccelerationCapacity(model)) {
    if (settings_.capacityMode == AccelerationCapacity::Mode::KneeCoupled && !settings_.passivePath)
        throw InputError("CMC settings", "capacityMode",
                         "the coupled capacity mode needs the knee's passive path (a kinematic-knee table)");
    if (targets_.empty()) throw InputError("CMC targets", "", "no tracked coordinates");
    if (!(settings_.window_s > 0)) throw InputError("CMC settings", "window_s", "the window length must be positive");
    if (!(settings_.activationChangeTime_s >= 0) || !std::isfinite(settings_.activationChangeTime_s))
        throw InputError("CMC settings", "activation_change_time_s",
                         "the time constant of the activation-change cost must be finite and >= 0 s");
    windowLength_ = settings_.window_s;
    optimizer_.setUseIpoptOnly(settings_.ipoptOnly);
    if (model_.getNumMuscles() == 0)
        throw InputError(model_.spec().sourceFile, "muscles", "CMC needs a model with muscles; this one has none");
    for (const MuscleCmcTarget& t : targets_) {
        coords_.push_back(model_.findCoordinate(t.coordinate));  // InputError names the model file
        if (!t.trajectory) throw InputError("CMC target '" + t.coordinate + "'", "trajectory", "no trajectory given");
        if (!(t.kp > 0) || !(t.kv > 0))
            throw InputError("CMC target '" + t.coordinate + "'", "kp, kv",
                             "the gains of tracked coordinate '" + t.coordinate + "' must be positive (kp = " +
                                 std::to_string(t.kp) + ", kv = " + std::to_string(t.kv) + ")");
        if (!(t.reserveOptimalForce >= 0))
            throw InputError("CMC target '" + t.coordinate + "'", "reserveOptimalForce",
                             "the reserve of '" + t.coordinate + "' must be >= 0");
    }
    // One reserve actuator per tracked coordinate (a zero optimal force bounds
    // its control at 0), on the coordinate's own mobility.
    for (const KneeModel::Coordinate& c : coords_)
        reserves_.emplace_back(model_.forces(), model_.matter().getMobilizedBody(c.body),
                               SimTK::MobilizerUIndex(c.mobilizerQ), 0.0);
    model_.system().realizeTopology();
    if (settings_.kneePose == MuscleCmcSettings::KneePose::PassivePath && model_.hasTibiofemoralJoint()) {
        if (!settings_.kneePosePath)
            throw InputError("CMC settings", "kneePosePath",
                             "the passive-path knee pose needs the knee's passive path (a kinematic-knee table)");
        const KinematicKneeTable& t = *settings_.kneePosePath;
        kneeFreeQ_ = model_.secondaryKneeQs(model_.system().getDefaultState());
        // secondaryKneeQs' order: the Bushing's adduction, internal rotation,
        // tz, tx, ty (TibiofemoralJoint::QIndex 1-5), then the patella's path q
        // (ty - ty0: its increments are those of the table's patella ty).
        for (const std::vector<double>* column :
             {&t.adduction_rad, &t.internalRotation_rad, &t.tz_m, &t.tx_m, &t.ty_m, &t.patellaTy_m})
            if (kneeFreePath_.size() < kneeFreeQ_.size())
                kneeFreePath_.push_back(kinematicKneeSplineOfExtension(t.flexion_rad, *column));
    }

    const int M = model_.getNumMuscles(), K = int(targets_.size());
    double meanVolume = 0;
    for (int m = 0; m < M; ++m) {
        const ThelenMuscleParams& p = model_.muscle(m).getParams();
        volumeWeight_.push_back(p.maxIsometricForce_N * p.optimalFiberLength_m);
        meanVolume += volumeWeight_.back() / M;
    }
    for (double& w : volumeWeight_) w /= meanVolume;
    activeForce_N_.assign(M, 0.0);
    passiveForce_N_.assign(M, 0.0);
    problem_.n = M + K;
    problem_.m = K;
    problem_.weight = volumeWeight_;
    problem_.center.assign(M + K, 0.0);
    problem_.lower.assign(M + K, 0.0);
    problem_.upper.assign(M + K, 1.0);
    for (int m = 0; m < M; ++m) problem_.lower[m] = model_.muscle(m).getParams().minimumActivation;
    for (int k = 0; k < K; ++k) {
        problem_.weight.push_back(settings_.reserveWeight);
        const double bound = targets_[k].reserveOptimalForce > 0 ? settings_.reserveControlBound : 0.0;
        problem_.lower[M + k] = -bound;
        problem_.upper[M + k] = bound;
    }
    problem_.A.assign(size_t(K) * (M + K), 0.0);
    problem_.b.assign(K, 0.0);
    window_.target.assign(K, 0.0);
    window_.value.assign(K, 0.0);
    window_.error.assign(K, 0.0);
    window_.desiredAcceleration.assign(K, 0.0);
    window_.reserve.assign(K, 0.0);
    window_.optimalActivation.assign(M, 0.0);
    window_.desiredForce_N.assign(M, 0.0);
    window_.excitation.assign(M, 0.0);
    udot0_.assign(K, 0.0);
    desiredQAcceleration_.assign(K, 0.0);
    pathAcceleration_.assign(M, 0.0);
    starts_.assign(M, MuscleWindowStart{});
    R_.resize(K, K);
}

std::string MuscleCmc::reserveHint() const {
    for (const MuscleCmcTarget& t : targets_)
        if (t.reserveOptimalForce > 0) return "";
    return " (there are no reserve actuators: the muscles alone cannot produce the desired accelerations)";
}

void MuscleCmc::linearize(const SimTK::State& s, double loadsTime_s) {
    const SimTK::MultibodySystem& system = model_.system();
    const SimTK::SimbodyMatterSubsystem& matter = model_.matter();
    system.realize(s, SimTK::Stage::Dynamics);
    if (trackedU_.empty())
        for (const KneeModel::Coordinate& c : coords_) trackedU_.push_back(model_.uIndex(s, c));
    // Capacities per newton of each muscle's tension (AccelerationCapacity).
    capacity_.compute(s, trackedU_, settings_.capacityMode, C_);
    // The accelerations of the same (constrained) system with every force as
    // it is, reserves off; then the muscles' current tendon forces taken out
    // through their capacities (linear in the forces).
    work_ = s;
    if (loadsTime_s != s.getTime()) work_.setTime(loadsTime_s);  // time-dependent loads and motions (settings)
    if (settings_.capacityMode == AccelerationCapacity::Mode::KneeConstrained)
        model_.setKinematicKneeConstraintsEnabled(work_, true);
    if (settings_.capacityMode == AccelerationCapacity::Mode::KneeCoupled)
        for (const SimTK::Constraint& c : capacity_.kneeCouplingConstraints()) c.enable(work_);
    for (const auto& r : reserves_) r.setForce(work_, 0.0);
    system.realize(work_, SimTK::Stage::Acceleration);
    const int M = model_.getNumMuscles(), K = int(coords_.size());
    for (int k = 0; k < K; ++k) {
        double u = work_.getUDot()[trackedU_[k]];
        for (int m = 0; m < M; ++m) u -= C_(k, m) * model_.muscle(m).getTendonForce(s);
        udot0_[k] = u;
    }
    // Reserve capacities: unit generalized force on each tracked mobility.
    mobility_.resize(work_.getNU());
    bodyForces_.resize(matter.getNumBodies());
    mobility_ = 0;
    bodyForces_ = SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0));
    matter.calcAcceleration(work_, mobility_, bodyForces_, udotVel_, A_GB_);  // velocity terms only
    for (int j = 0; j < K; ++j) {
        mobility_ = 0;
        mobility_[trackedU_[j]] = 1.0;
        matter.calcAcceleration(work_, mobility_, bodyForces_, udot_, A_GB_);
        for (int k = 0; k < K; ++k) R_(k, j) = udot_[trackedU_[k]] - udotVel_[trackedU_[k]];
    }
}

void MuscleCmc::assembleProblem() {
    // Static optimization rows (step 3): for each tracked coordinate k,
    //   sum_m C(k,m) (F_passive_m + a_m F_active_m) + sum_j R(k,j) r_j Fopt_j
    //     = q''*_k - udot0_k.
    const int M = model_.getNumMuscles(), K = int(coords_.size()), n = M + K;
    for (int k = 0; k < K; ++k) {
        double b = desiredQAcceleration_[k] - udot0_[k];
        for (int m = 0; m < M; ++m) {
            problem_.A[size_t(k) * n + m] = C_(k, m) * activeForce_N_[m];
            b -= C_(k, m) * passiveForce_N_[m];
        }
        for (int j = 0; j < K; ++j) problem_.A[size_t(k) * n + M + j] = R_(k, j) * targets_[j].reserveOptimalForce;
        problem_.b[k] = b;
    }
}

const MuscleCmcWindow& MuscleCmc::solveWindow(SimTK::State& s) {
    const double t = s.getTime(), T = windowLength_;
    const int M = model_.getNumMuscles(), K = int(coords_.size());
    MuscleCmcWindow& w = window_;
    w.time = t;
    w.optimizerSuccess = false;  // until this window's optimization succeeds
    w.optimizerStatus = "not solved";
    double clock0 = cpuSeconds(), clock1;
    auto lap = [&](double& into) {
        clock1 = cpuSeconds();
        into += clock1 - clock0;
        clock0 = clock1;
    };
    // 1. Eq 17, in the user's sign; the mobility's acceleration is sign times it.
    time_[0] = t;
    timeAhead_[0] = t + T;
    const SimTK::Vector &tt = time_, &tT = timeAhead_;
    static const SimTK::Array_<int> d1(1, 0), d2(2, 0);
    model_.system().realize(s, SimTK::Stage::Velocity);
    for (int k = 0; k < K; ++k) {
        const SimTK::Function& f = *targets_[k].trajectory;
        const double qexp = f.calcValue(tt), qdexp = f.calcDerivative(d1, tt), qddexpT = f.calcDerivative(d2, tT);
        const double q = model_.coordinateValue(s, coords_[k]), qd = model_.coordinateSpeed(s, coords_[k]);
        w.target[k] = qexp;
        w.value[k] = q;
        w.error[k] = q - qexp;
        w.desiredAcceleration[k] = qddexpT + targets_[k].kv * (qdexp - qd) + targets_[k].kp * (qexp - q);
        const double limit = coords_[k].rotational ? settings_.maxTrackingError_rad : settings_.maxTrackingError_m;
        if (std::abs(w.error[k]) > limit)
            throw CmcError(t, "tracking diverged: '" + targets_[k].coordinate + "' is " +
                                  std::to_string(coords_[k].rotational ? w.error[k] * 180 / SimTK::Pi : w.error[k]) +
                                  (coords_[k].rotational ? " deg" : " m") + " from its target (limit " +
                                  std::to_string(coords_[k].rotational ? limit * 180 / SimTK::Pi : limit) +
                                  (coords_[k].rotational ? " deg)" : " m)"));
        if (!std::isfinite(w.desiredAcceleration[k]))
            throw CmcError(t, "the desired acceleration of '" + targets_[k].coordinate +
                                  "' is not finite (NaN in its trajectory or in the state)");
    }
    // The pose the window asks for at t + T: the tracked coordinates moving as
    // Eq 17 asks, q + qdot T + qddot* T^2 / 2, every other coordinate at its
    // current speed (a Position-level prescribed Motion puts its mobilizer at
    // t + T exactly once the time is moved there).
    // With a 6-dof knee, as MuscleCmcSettings::kneePose says: its free
    // coordinates (secondary tibiofemoral, patella) have no predicted pose that
    // works over the whole cycle. Measured (docs/investigations/
    // cmc_linearization_pose.md): at their speeds the intact knee tracks 1.35 deg (start pose 2.82)
    // but with reserves RMS 15 / 22 N m (1.8 / 8.3) in pre-swing and swing,
    // where the unloaded knee's secondaries rattle and their speeds mispredict;
    // along the passive path 2.59 deg and reserves 11 / 11 N m (the loaded
    // knee's rotations do not follow that path).
    const bool atEnd = settings_.timeDependentLoadsAtWindowEnd;
    const bool poseAtEnd =
        atEnd && (!model_.hasTibiofemoralJoint() || settings_.kneePose == MuscleCmcSettings::KneePose::Speeds ||
                  settings_.kneePose == MuscleCmcSettings::KneePose::PassivePath);
    if (settings_.predictPathAcceleration || poseAtEnd) {
        pathState_ = s;
        if (poseAtEnd) pathState_.setTime(t + T);
        pathState_.updQ() += T * s.getQDot();
        for (int k = 0; k < K; ++k)
            pathState_.updQ()[model_.qIndex(s, coords_[k])] += 0.5 * T * T * coords_[k].sign * w.desiredAcceleration[k];
        if (poseAtEnd && !kneeFreePath_.empty()) {
            // KneePose::PassivePath: the free knee coordinates follow the
            // passive path's change over the predicted flexion increment,
            // keeping their offset from it (the loaded knee is off the path).
            const SimTK::QIndex e = model_.extensionQ(s);
            const double qe0 = s.getQ()[e], qe1 = pathState_.getQ()[e];
            for (size_t i = 0; i < kneeFreeQ_.size(); ++i)
                pathState_.updQ()[kneeFreeQ_[i]] =
                    s.getQ()[kneeFreeQ_[i]] + kneeFreePath_[i].value(qe1) - kneeFreePath_[i].value(qe0);
        }
        model_.system().realize(pathState_, SimTK::Stage::Position);
    }
    // Path accelerations: each path's length at that pose.
    if (settings_.predictPathAcceleration) {
        for (int m = 0; m < M; ++m) {
            const ThelenMuscle& mus = model_.muscle(m);
            const double L1 = mus.getPathLength(pathState_);
            pathAcceleration_[m] = 2 * (L1 - mus.getPathLength(s) - mus.getLengtheningSpeed(s) * T) / (T * T);
        }
    }
    lap(stats_.desiredAccelerations_s);
    // 2. Linearization, of the acceleration at the window's end (the time Eq 17
    // and the force lines refer to) or, the seed's formulation, at its start.
    // At the end, the pose is the one the window asks for, not the start's:
    // under the measured GRF the baseline is hundreds of rad/s^2 balanced by
    // the muscles, and the leg's motion over one window (a knee turning ~0.03
    // rad under a load whose point is fixed in the ground) changes it and the
    // capacities by 5-10 % (gait loading response; tests/diagnostics/
    // gait_acceleration_prediction). The muscles' fiber states stay the start's:
    // udot0 takes their forces out at that pose, whatever they are.
    // (A 6-dof knee: per kneePose, see poseAtEnd above.)
    if (poseAtEnd)
        linearize(pathState_, t + T);
    else
        linearize(s, atEnd ? t + T : t);
    lap(stats_.linearize_s);
    // 3. Static optimization over activations (and reserve controls).
    // Each muscle's force at the window's end is, to first order, linear in its
    // mean activation over the window, between what the floor excitation and
    // full excitation reach (MuscleDynamicsInversion): F = F_lo + (a - a_lo) k
    // with k = (F_hi - F_lo)/(a_hi - a_lo), a in [a_lo, a_hi]. So the
    // optimization never asks for a force the muscle cannot deliver in T.
    for (int m = 0; m < M; ++m) {
        const ThelenMuscle& mus = model_.muscle(m);
        const ThelenMuscleParams& p = mus.getParams();
        MuscleWindowStart& start = starts_[m];  // kept for step 4
        start = {mus.getActivation(s), mus.getFiberLength(s), mus.getPathLength(s), mus.getLengtheningSpeed(s),
                 pathAcceleration_[m]};
        const double aLo = meanActivationForExcitation(start.activation, p.minimumActivation, T, p);
        const double aHi = meanActivationForExcitation(start.activation, 1.0, T, p);
        const ReachableForces reach = reachableTendonForces(start, T, p);  // at floor and full excitation
        activeForce_N_[m] = (reach.max_N - reach.min_N) / (aHi - aLo);     // N per unit activation
        passiveForce_N_[m] = reach.min_N - aLo * activeForce_N_[m];        // F = passive + a * active
        if (!std::isfinite(activeForce_N_[m]) || !std::isfinite(passiveForce_N_[m]))
            throw CmcError(t, "muscle '" + p.name + "': its reachable force range is not finite (fiber length " +
                                  std::to_string(start.fiberLength_m) + " m, path length " +
                                  std::to_string(start.pathLength_m) + " m)");
        problem_.lower[m] = aLo;
        problem_.upper[m] = aHi;
        // The cost on the change of activation over the window (not in the seed;
        // MuscleCmc.h): kappa V (a - a0)^2, a0 the activation at the window's
        // start. Zero when the window keeps the activation; the optimizer's
        // variable is the window's mean activation on the straight force line,
        // so at a steady state the term is zero to that line's error
        // (tests/test_cmc_activation_change.cpp: 2-4 % of the sharing).
        //   V a^2 + kappa V (a - a0)^2 = (1 + kappa) V (a - kappa a0 / (1 + kappa))^2 + const.
        const double kappa = settings_.activationChangeTime_s / T;
        problem_.weight[m] = (1 + kappa) * volumeWeight_[m];
        problem_.center[m] = kappa * start.activation / (1 + kappa);
    }
    for (int k = 0; k < K; ++k) desiredQAcceleration_[k] = coords_[k].sign * w.desiredAcceleration[k];
    assembleProblem();
    lap(stats_.bounds_s);
    const StaticOptimizationResult r = optimizer_.solve(problem_);
    lap(stats_.optimize_s);
    stats_.optimizerIterations += r.iterations;
    stats_.ipoptFallbacks += r.usedIpopt ? 1 : 0;
    w.optimizerStatus = r.status;
    w.optimizerSuccess = r.success;
    w.optimizerIterations = r.iterations;
    w.constraintViolation = r.constraintViolation;
    if (!r.success) throw CmcError(t, "static optimization: " + r.status + reserveHint());
    // 4. Excitations that deliver the optimal forces at t + T.
    w.saturatedMuscles = 0;
    for (int m = 0; m < M; ++m) {
        const ThelenMuscle& mus = model_.muscle(m);
        w.optimalActivation[m] = r.x[m];
        w.desiredForce_N[m] = r.x[m] * activeForce_N_[m] + passiveForce_N_[m];
        const ExcitationSolution e = excitationForTendonForce(w.desiredForce_N[m], starts_[m], T, mus.getParams());
        w.excitation[m] = e.excitation;
        w.saturatedMuscles += e.saturated ? 1 : 0;
        mus.setExcitation(s, e.excitation);
    }
    for (int k = 0; k < K; ++k) {
        const double g = r.x[M + k] * targets_[k].reserveOptimalForce;  // on the mobility
        reserves_[k].setForce(s, g);
        w.reserve[k] = coords_[k].sign * g;
    }
    lap(stats_.excitations_s);
    ++stats_.windows;
    return w;
}

void MuscleCmc::initializeActivations(SimTK::State& s) {
    // A static start on a target outside the model's range is the input's
    // fault (InputError, before any work), not a failure of the start.
    checkTargetsWithinRanges(s.getTime(), s.getTime());
    try {
        initializeActivationsOnce(s);
    } catch (const CmcError&) {
        throw;
    } catch (const std::exception& e) {
        throw CmcError(s.getTime(), std::string("initialization: ") + e.what());
    }
}

void MuscleCmc::initializeActivationsOnce(SimTK::State& s) {
    const int M = model_.getNumMuscles(), K = int(coords_.size());
    SimTK::Vector tt(1, s.getTime());
    static const SimTK::Array_<int> d2(2, 0);
    for (int pass = 0; pass < 4; ++pass) {
        model_.system().realize(s, SimTK::Stage::Velocity);
        linearize(s, s.getTime());
        for (int k = 0; k < K; ++k)
            desiredQAcceleration_[k] = coords_[k].sign * targets_[k].trajectory->calcDerivative(d2, tt);
        for (int m = 0; m < M; ++m) {
            const ThelenMuscle& mus = model_.muscle(m);
            const ThelenMuscleParams& p = mus.getParams();
            const ThelenFiberState f = mus.calcFiberState(s);
            activeForce_N_[m] = p.maxIsometricForce_N * f.cosPennation * f.activeForceLength;  // isometric
            passiveForce_N_[m] = p.maxIsometricForce_N * f.cosPennation * f.normPassiveForce;
            problem_.lower[m] = p.minimumActivation;  // a static start: any activation
            problem_.upper[m] = 1.0;
            problem_.weight[m] = volumeWeight_[m];  // and no change cost: the seed's static optimum
            problem_.center[m] = 0.0;
        }
        assembleProblem();
        const StaticOptimizationResult r = optimizer_.solve(problem_);
        if (!r.success) throw CmcError(s.getTime(), "initial static optimization: " + r.status + reserveHint());
        for (int m = 0; m < M; ++m) {
            model_.muscle(m).setActivation(s, r.x[m]);
            model_.muscle(m).setExcitation(s, r.x[m]);
        }
        for (int k = 0; k < K; ++k) reserves_[k].setForce(s, r.x[M + k] * targets_[k].reserveOptimalForce);
        model_.equilibrateMuscles(s);
        // The knee's free coordinates (secondary tibiofemoral, patella) settle
        // under the new muscle forces; otherwise the first window starts with the
        // patella accelerating and the tendons unloading.
        if (settings_.equilibrateKneeAtStart && model_.hasTibiofemoralJoint()) {
            EquilibriumOptions eo;
            eo.maxStepPerQ = model_.secondaryKneeMaxSteps();
            // Stiff tendons: fibers re-equilibrated at every trial configuration,
            // or the solution would not survive their equilibration afterwards.
            eo.onConfigurationChange = [this](SimTK::State& st) { model_.equilibrateMuscles(st); };
            const SimTK::Vector u = s.getU();
            const EquilibriumResult er = solveStaticEquilibrium(model_.system(), s, model_.secondaryKneeQs(s), eo);
            s.updU() = u;  // the solver zeroes speeds; keep the caller's
            if (!er.converged)
                throw CmcError(s.getTime(), "the knee finds no static equilibrium at the start (residual " +
                                                std::to_string(er.residual) + ")");
        }
    }
}

void MuscleCmc::integrateWindow(SimTK::State& s, double t1) {
    const double clock0 = cpuSeconds();
    const WindowIntegrationCounts n = integrateOverWindow(model_.system(), s, t1, settings_.integratorAccuracy);
    stats_.realizations += n.realizations;
    stats_.stepsTaken += n.stepsTaken;
    stats_.stepsAttempted += n.stepsAttempted;
    stats_.errorTestFailures += n.errorTestFailures;
    stats_.integrate_s += cpuSeconds() - clock0;
}

void MuscleCmc::checkTargetsWithinRanges(double t0, double tEnd) const {
    for (size_t k = 0; k < targets_.size(); ++k) {
        const KneeModel::Coordinate& c = coords_[k];
        if (const auto e = findRangeExcursion(c, *targets_[k].trajectory, t0, tEnd))
            throw InputError(model_.spec().sourceFile, "range of coordinate " + c.name,
                             "the target of '" + c.name + "' " + describeRangeExcursion(c, *e));
    }
}

bool MuscleCmc::run(SimTK::State& s, double tEnd, const Observer& observe, const std::atomic<bool>* stop) {
    checkTargetsWithinRanges(s.getTime(), tEnd);
    while (s.getTime() < tEnd - 1e-12) {
        if (stop && stop->load(std::memory_order_relaxed)) {
            windowLength_ = settings_.window_s;
            return false;
        }
        // The last window may be shorter; Eq 17 and the inversion use its length.
        windowLength_ = std::min(settings_.window_s, tEnd - s.getTime());
        try {
            solveWindow(s);
            integrateWindow(s, s.getTime() + windowLength_);
        } catch (const CmcError&) {
            if (observe) observe(s, window_);  // the failing window's record, at its start
            throw;
        } catch (const std::exception& e) {  // e.g. a muscle with no equilibrium, a Simbody error
            if (observe) observe(s, window_);
            throw CmcError(s.getTime(), e.what());
        }
        if (observe) observe(s, window_);
    }
    windowLength_ = settings_.window_s;
    return true;
}

}  // namespace kneesim
