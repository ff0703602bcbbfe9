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
//   3. static optimization (StaticOptimizer, Ipopt): activations a (and
//      reserve controls r) minimizing sum (V_m / mean V) a_m^2 + w_r sum r^2
//      subject to udot0 + C (a F_active + F_passive) + R r = q''*, with
//      F_active = Fmax cos(alpha) f_L f_V at the current fiber state and
//      F_passive = Fmax cos(alpha) f_PE; V_m = Fmax LMopt (muscle volume up to
//      the specific tension, Happee 1994);
//   4. excitations that deliver those forces at t+T (MuscleDynamicsInversion:
//      Eqs 9-15 inverted);
//   5. forward integration over the window with excitations and reserves held;
//      every coordinate not tracked or held stays free (the knee's secondary
//      motion is predicted).
// Reserve actuators (ideal torques on the tracked coordinates) are optional;
// their use is recorded in every window.
#include "kneesim/AccelerationCapacity.h"
#include "kneesim/KneeModel.h"
#include "kneesim/StaticOptimizer.h"

#include <simbody/Simbody.h>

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
    double reserveWeight = 1.0;        ///< vs muscle weights normalised to a mean of 1
    double reserveControlBound = 1e4;  ///< |r| <= this
    /// initializeActivations() also puts the 6-dof knee's secondary coordinates
    /// and the patella in static equilibrium under the initial muscle forces.
    bool equilibrateKneeAtStart = true;
};

/// One window: what was asked, what the optimizer chose, what was sent.
struct MuscleCmcWindow {
    double time = 0;
    std::vector<double> target, value, error, desiredAcceleration;  ///< per tracked coordinate (user units)
    std::vector<double> optimalActivation, desiredForce_N, excitation;  ///< per muscle
    std::vector<double> reserve;  ///< per tracked coordinate: generalized force (N m or N), user sign
    std::string optimizerStatus;
    bool optimizerSuccess = false;
    int optimizerIterations = 0;
    double constraintViolation = 0;  ///< max |A x - b| of the static optimization (1/s^2)
    int saturatedMuscles = 0;        ///< muscles whose force is out of reach in one window
};

/// Where a run's time goes (process CPU seconds, summed over windows) and how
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
    int ipoptFallbacks = 0;             ///< windows whose optimization needed Ipopt
};

/// A window that cannot be solved or integrated; what() names the time and the
/// cause. The windows recorded so far stay with the caller's observer.
class MuscleCmcError : public std::runtime_error {
public:
    MuscleCmcError(double time, const std::string& cause);
    double time() const { return time_; }

private:
    double time_;
};

class MuscleCmc {
public:
    /// Adds the knee constraints (disabled) and reserve actuators to `model`:
    /// construct before making states. Throws InputError for an unknown
    /// coordinate and std::invalid_argument for non-positive gains or window.
    MuscleCmc(KneeModel& model, std::vector<MuscleCmcTarget> targets, MuscleCmcSettings settings = {});

    /// Set activations to the static optimization's solution at the state's
    /// time (no feedback error assumed), put the fibers in equilibrium and (see
    /// MuscleCmcSettings::equilibrateKneeAtStart) the knee's free coordinates
    /// too, a few times over, so the first window does not start from
    /// arbitrary forces.
    void initializeActivations(SimTK::State& s);

    /// Called after each window's forward step with the state at its end and the
    /// window's record.
    using Observer = std::function<void(const SimTK::State&, const MuscleCmcWindow&)>;
    /// Track from the state's time to tEnd; `s` ends at the last state reached.
    void run(SimTK::State& s, double tEnd, const Observer& observe = {});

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
    void linearize(const SimTK::State& s);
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
    MuscleCmcStats stats_;
    std::vector<double> volumeWeight_, activeForce_N_, passiveForce_N_;
    // Workspaces (sized once).
    std::vector<SimTK::UIndex> trackedU_;
    SimTK::Matrix C_;                  // tracked x muscles, per newton
    SimTK::Matrix R_;                  // tracked x tracked: reserve capacities per N m
    std::vector<double> udot0_;        // tracked accelerations with no muscle force or reserve
    SimTK::State work_;
    SimTK::Vector mobility_, udot_, udotVel_;
    SimTK::Vector_<SimTK::SpatialVec> bodyForces_, A_GB_;
};

}  // namespace kneesim
