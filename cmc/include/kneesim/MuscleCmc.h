#pragma once
// MuscleCmc: Computed Muscle Control of a KneeModel's Thelen muscles (seed
// Appendix C; Thelen and Anderson 2006), with the seed's constraint-based
// acceleration capacities. Per control window of length T, at time t:
//   1. desired accelerations of the tracked coordinates (Eq 17):
//        q''*(t+T) = q''exp(t+T) + kv (q'exp(t) - q'(t)) + kp (qexp(t) - q(t));
//   2. the linearization: each muscle's acceleration capacity C (tracked
//      accelerations per newton of tendon force; AccelerationCapacity, with the
//      knee constraints enabled on a State copy in the constrained modes), and
//      the accelerations with every muscle force removed, on the same
//      constrained copy: udot0 = udot(current forces) - C F(current);
//   3. static optimization (StaticOptimizer, Ipopt): variables a (each
//      muscle's mean activation over the window) and reserve controls r,
//      minimizing sum (V_m / mean V) [a_m^2 + kappa (a_m - a_m0)^2] + w_r sum r^2
//      (a_m0: the activation at the window's start; kappa = tau_c / T,
//      MuscleCmcSettings::activationChangeTime_s; 0 in the seed) subject to
//      udot0 + C F(a) + R r = q''*, where F(a) is the muscle's tendon force at
//      the window's end as a straight line through what the floor and the full
//      excitation reach in T (MuscleDynamicsInversion), a bounded to that
//      range, so no muscle is asked for a force it cannot deliver in one window;
//      V_m = Fmax LMopt (muscle volume up to the specific tension, Happee 1994).
//      (initializeActivations, for a static start, uses the isometric line
//      F = Fmax cos(alpha) (f_PE + a f_L) instead.)
//   4. excitations that deliver those forces at t+T (MuscleDynamicsInversion:
//      Eqs 9-15 inverted);
//   5. forward integration over the window with excitations and reserves held;
//      every coordinate not tracked or held stays free (the knee's secondary
//      motion is predicted).
// Reserve actuators (ideal torques on the tracked coordinates) are optional;
// their use is recorded in every window.
#include "kneesim/AccelerationCapacity.h"
#include "kneesim/CmcError.h"
#include "kneesim/KinematicKnee.h"
#include "kneesim/MuscleDynamicsInversion.h"
#include "kneesim/KneeModel.h"
#include "kneesim/StaticOptimizer.h"

#include <simbody/Simbody.h>

#include <atomic>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace kneesim {

/// A coordinate to track, in the user's convention (KneeModel::Coordinate:
/// knee_flexion positive in flexion), rad or m.
struct MuscleCmcTarget {
    std::string coordinate;
    std::shared_ptr<const SimTK::Function> trajectory;  ///< of time, with 1st and 2nd derivatives
    double kp = 100, kv = 20;                           ///< Eq 17 gains (1/s^2, 1/s), > 0
    /// Reserve actuator on this coordinate: N m (or N) per unit control; 0 for
    /// none. Its control costs reserveWeight * r^2.
    double reserveOptimalForce = 1.0;
};

struct MuscleCmcSettings {
    double window_s = 0.01;
    double integratorAccuracy = 1e-4;
    AccelerationCapacity::Mode capacityMode = AccelerationCapacity::Mode::KneeConstrained;
    /// The knee's passive path (secondary coordinates and patella against
    /// flexion) for Mode::KneeCoupled; required in that mode.
    std::shared_ptr<const KinematicKneeTable> passivePath;
    double reserveWeight = 1.0;        ///< vs muscle weights normalised to a mean of 1
    double reserveControlBound = 1e4;  ///< |r| <= this
    /// initializeActivations() also puts the 6-dof knee's secondary coordinates
    /// and the patella in static equilibrium under the initial muscle forces.
    bool equilibrateKneeAtStart = true;
    /// Solve every static optimization with Ipopt (the reference) instead of
    /// the exact dual method with Ipopt as its fallback (StaticOptimizer).
    bool ipoptOnly = false;
    /// A tracked coordinate this far from its target stops the run with a
    /// CmcError (the simulation has diverged; its numbers would be meaningless).
    double maxTrackingError_rad = 0.5, maxTrackingError_m = 0.05;
    /// Each muscle's path length over the window extrapolated to second order:
    /// its length at t+T from the kinematics the window asks for (tracked
    /// coordinates with their desired accelerations, the others at their
    /// current speeds) gives the path's lengthening acceleration for the
    /// window predictor (MuscleDynamicsInversion). false: linear (L0 + Ldot t).
    bool predictPathAcceleration = true;
    /// The cost on each muscle's change of activation over a window (step 3):
    /// kappa V_m (a_m - a_m0)^2, a_m0 its activation at the window's start,
    /// kappa = activationChangeTime_s / T. 0 is the seed's formulation, whose
    /// excitations ring between floor and full excitation from window to window
    /// and ratchet antagonists up (cmc/README.md, "The 10 ms ratchet"). The term
    /// is zero for a window that keeps the activation, so a steady state of the
    /// seed's formulation stays one (to the error of the straight force line, on
    /// which the optimizer's mean activation lives); within the freedom the
    /// desired accelerations leave, activations relax toward the seed's optimum
    /// with about this time constant (s).
    double activationChangeTime_s = 0;
    /// Step 2's linearization (udot0 and the capacities) evaluated at the
    /// window's end, t + T: every load that is a function of time (a measured
    /// ground reaction, ExternalLoadSeries) and every prescribed motion are
    /// then those of t + T, the time Eq 17 and the muscle force lines refer to,
    /// and the pose is the one the window asks for at t + T (tracked
    /// coordinates q + qdot T + qddot* T^2 / 2, the others q + qdot T), not
    /// the start's: with a large external load the leg's motion over one window
    /// changes the baseline by tens of rad/s^2 (the gait study's GRF). On a model with a
    /// 6-dof knee, kneePose says what pose (default: the time only, the start's
    /// pose; cmc/README.md, "Linearization pose"). false (the seed's formulation): at t and the
    /// start's pose. With a ground reaction rising ~9 kN/s in loading
    /// response, the light foot sees a bias of ~200 rad/s^2 per window at t,
    /// which Eq 17's proportional feedback can only balance with a steady
    /// error (tens of degrees at the ankle; GaitStudy.h).
    bool timeDependentLoadsAtWindowEnd = false;
    /// With timeDependentLoadsAtWindowEnd on a model with a 6-dof knee: the
    /// pose of the knee's free coordinates (the five secondary tibiofemoral
    /// ones and the patella) in the linearization and the path-length
    /// prediction (cmc/README.md, "Linearization pose").
    ///  - Start: the window's start pose, with the time moved to t + T (the
    ///    path lengths: the free coordinates at their speeds).
    ///  - Speeds: q + qdot T, as every other untracked coordinate.
    ///  - PassivePath: moved along kneePosePath by the window's predicted
    ///    flexion increment, keeping their present offset from that path:
    ///    q_i(t + T) = q_i(t) + s_i(theta(t + T)) - s_i(theta(t)).
    enum class KneePose { Start, Speeds, PassivePath };
    KneePose kneePose = KneePose::Start;
    /// The passive path (kinematic-knee table) KneePose::PassivePath moves
    /// the free coordinates along; required in that mode.
    std::shared_ptr<const KinematicKneeTable> kneePosePath;
};

/// One window: what was asked, what the optimizer chose, what was sent.
struct MuscleCmcWindow {
    double time = 0;
    std::vector<double> target, value, error, desiredAcceleration;  ///< per tracked coordinate (user units)
    /// Per muscle: the optimizer's variable (mean activation over the window on
    /// the force line of step 3), the force it asks for at the window's end,
    /// and the excitation sent.
    std::vector<double> optimalActivation, desiredForce_N, excitation;
    std::vector<double> reserve;  ///< per tracked coordinate: generalized force (N m or N), user sign
    std::string optimizerStatus;
    bool optimizerSuccess = false;
    int optimizerIterations = 0;
    double constraintViolation = 0;  ///< max |A x - b| of the static optimization (1/s^2)
    int saturatedMuscles = 0;        ///< muscles whose force is out of reach in one window
};

/// Where a run's time goes (CPU seconds of the calling thread, summed over windows) and how
/// much the forward integration works; reset by resetStats().
struct MuscleCmcStats {
    int windows = 0;
    double desiredAccelerations_s = 0;  ///< step 1
    double linearize_s = 0;             ///< step 2: capacities, udot0, reserve capacities
    double bounds_s = 0;                ///< step 3 set-up: reachable forces per muscle
    double optimize_s = 0;              ///< step 3: the static optimization
    double excitations_s = 0;           ///< step 4: dynamics inversion
    double integrate_s = 0;             ///< step 5: forward integration
    long long realizations = 0;         ///< integrator realizations (derivative evaluations)
    long long stepsTaken = 0, stepsAttempted = 0, errorTestFailures = 0;
    long long optimizerIterations = 0;
    int ipoptFallbacks = 0;  ///< windows whose optimization needed Ipopt
};

class MuscleCmc {
public:
    /// Adds the knee constraints (disabled) and reserve actuators to `model`:
    /// construct before making states. Throws InputError for bad set-up (an
    /// unknown coordinate, non-positive gains or window, no muscles); run-time
    /// failures are CmcError (the two exception types of this library).
    MuscleCmc(KneeModel& model, std::vector<MuscleCmcTarget> targets, MuscleCmcSettings settings = {});

    /// Set activations to the static optimization's solution at the state's
    /// time (no feedback error assumed), put the fibers in equilibrium and (see
    /// MuscleCmcSettings::equilibrateKneeAtStart) the knee's free coordinates
    /// too, a few times over, so the first window does not start from
    /// arbitrary forces. @throws InputError if a target at the state's time is
    /// outside its coordinate's range (as run() checks the whole trajectory).
    void initializeActivations(SimTK::State& s);

    /// Throw InputError (naming the model file and the coordinate) if a target
    /// leaves its coordinate's range between t0 and tEnd. run() checks this
    /// first; call it before initializeActivations() too, so that a target out
    /// of range (e.g. a degree column read as radians) is reported as such
    /// instead of as a start posture the knee cannot settle in.
    void checkTargetsWithinRanges(double t0, double tEnd) const;

    /// Called after each window's forward step with the state at its end and the
    /// window's record; and once more, with the state at its start and
    /// optimizerSuccess false, for a window that fails (before the CmcError).
    using Observer = std::function<void(const SimTK::State&, const MuscleCmcWindow&)>;
    /// Track from the state's time to tEnd; `s` ends at the last state reached.
    /// Every failure (the optimization, the integration, a muscle or Simbody
    /// error) comes out as a CmcError with the time. `stop`, if given, is polled
    /// before each window: once it is set, run returns false at the end of the
    /// window in progress (true: tEnd reached).
    /// Before the first window: every tracked target over [t, tEnd] must stay
    /// within its coordinate's range (the model file's range_deg / range_m), or
    /// an InputError names the coordinate, the value, the time and the range.
    bool run(SimTK::State& s, double tEnd, const Observer& observe = {}, const std::atomic<bool>* stop = nullptr);

    const KneeModel& model() const { return model_; }
    const std::vector<MuscleCmcTarget>& targets() const { return targets_; }
    const std::vector<KneeModel::Coordinate>& trackedCoordinates() const { return coords_; }
    const MuscleCmcSettings& settings() const { return settings_; }

    /// One window's steps 1-4 at the state's time; sets the excitations and
    /// reserves in `s` (public for tests and benchmarks).
    const MuscleCmcWindow& solveWindow(SimTK::State& s);

    const MuscleCmcStats& stats() const { return stats_; }
    void resetStats() { stats_ = MuscleCmcStats(); }

private:
    void linearize(const SimTK::State& s, double loadsTime_s);
    void initializeActivationsOnce(SimTK::State& s);
    std::string reserveHint() const;
    void assembleProblem();  // A, b from C_, R_, udot0_, the muscle force lines and desiredQAcceleration_
    void integrateWindow(SimTK::State& s, double t1);

    KneeModel& model_;
    std::vector<MuscleCmcTarget> targets_;
    MuscleCmcSettings settings_;
    std::vector<KneeModel::Coordinate> coords_;
    std::vector<SimTK::Force::MobilityConstantForce> reserves_;
    AccelerationCapacity capacity_;
    StaticOptimizer optimizer_;
    StaticOptimizationProblem problem_;
    MuscleCmcWindow window_;
    double windowLength_ = 0;  // this window's T (the last may be shorter)
    MuscleCmcStats stats_;
    std::vector<double> volumeWeight_, activeForce_N_, passiveForce_N_;
    // Workspaces (sized once).
    std::vector<SimTK::UIndex> trackedU_;
    SimTK::Matrix C_;                           // tracked x muscles, per newton
    SimTK::Matrix R_;                           // tracked x tracked: reserve capacities per N m
    std::vector<double> udot0_;                 // tracked accelerations with no muscle force or reserve
    std::vector<double> desiredQAcceleration_;  // Eq 17 in the mobilities' sign
    SimTK::State work_, pathState_;
    std::vector<double> pathAcceleration_;  // per muscle, m/s^2
    // KneePose::PassivePath: each free knee coordinate's q index and its
    // passive path as a function of the extension coordinate.
    std::vector<SimTK::QIndex> kneeFreeQ_;
    std::vector<NaturalCubicSpline> kneeFreePath_;
    std::vector<MuscleWindowStart> starts_;  // per muscle, this window's start (steps 3 and 4)
    SimTK::Vector mobility_, udot_, udotVel_;
    SimTK::Vector time_{1, 0.0}, timeAhead_{1, 0.0};  // Function arguments t and t + T
    SimTK::Vector_<SimTK::SpatialVec> bodyForces_, A_GB_;
};

}  // namespace kneesim
