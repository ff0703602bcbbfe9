#pragma once
// KneeFlexionTask: the seed's Chapter 4 dynamic simulation (the knee-flexion
// task imaged by Westphal et al. 2012), as a CMC setup on a lower-limb model:
//  - the held joints (the study's: pelvis supine, hip flexed, subtalar and
//    mtp) locked at the held posture (the external support of the rig);
//  - knee flexion tracked along a sine between two angles, starting at the
//    minimum;
//  - the ankle tracked at a fixed angle;
//  - the other five tibiofemoral coordinates and the patella free (predicted);
//  - gravity only: the seed's elastic and inertial loads on the distal tibia
//    (Figure 33) are the loading study's (LoadingStudy.h, kneesim-loading:
//    state-dependent force elements KneeFlexionStudy adds to the model), or an
//    external load series (kneesim-cmc --external-load) where a time series will do.
// The seed's numbers and every name (coordinates, joints) are in the study
// file models/studies/knee_flexion.toml (KneeFlexionStudy.h reads it, and says
// which ankle angle the task holds and why); nothing here knows the model's names.
#include "kneesim/KneeModel.h"
#include "kneesim/MuscleCmc.h"

#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace kneesim {

/// The task's numbers and names. No defaults: the seed's are in
/// models/studies/knee_flexion.toml (loadKneeFlexionStudy); unset numbers are
/// NaN and refused by setUpKneeFlexionTask.
struct KneeFlexionTaskOptions {
    static constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();
    std::string kneeCoordinate, ankleCoordinate;  ///< the tracked coordinates
    double minFlexion_deg = kUnset, maxFlexion_deg = kUnset, frequency_Hz = kUnset;
    double ankleAngle_deg = kUnset;
    double kneeKp = kUnset, kneeKv = kUnset;  ///< Eq 17 gains (1/s^2, 1/s)
    double ankleKp = kUnset, ankleKv = kUnset;
    double reserveOptimalForce_Nm = kUnset;  ///< 0: no reserves
    /// Joints (model file joint names) whose coordinates are held.
    std::vector<std::string> heldJoints;
    /// Values (deg) of held rotational coordinates at which they are held;
    /// the others stay at the model's default.
    std::map<std::string, double> heldPosture_deg;
    /// Coordinates of the held joints that follow these functions of time
    /// (user convention, rad or m) instead of being held, e.g. a hip flexion
    /// from an experiment.
    std::map<std::string, std::shared_ptr<const SimTK::Function>> prescribed;
};

/// Knee flexion (deg) of the task at time t (s): a sine starting at the minimum.
double kneeFlexionTaskTarget_deg(const KneeFlexionTaskOptions& o, double t_s);

/// Holds (or prescribes, see KneeFlexionTaskOptions::prescribed) the
/// coordinates of the held joints of `model` (call before making states) and
/// returns the CMC targets (knee, then ankle). Throws InputError if an option
/// is unset or out of range, the model lacks a joint or coordinate, or a
/// prescribed or posture name is not a coordinate of the held joints.
std::vector<MuscleCmcTarget> setUpKneeFlexionTask(KneeModel& model, const KneeFlexionTaskOptions& o);

/// Prescribe coordinates (user convention, rad or m) as functions of time,
/// generically (the gait task's pelvis and non-sagittal hip, a study's
/// recorded motions): a mobilizer whose coordinates are all prescribed gets a
/// prescribed Motion (no constraint equations in any realization), the others
/// one PrescribedMotion constraint per coordinate. Call before making states.
/// InputError (the model file) for an unknown coordinate or a null function.
void prescribeCoordinates(KneeModel& model,
                          const std::map<std::string, std::shared_ptr<const SimTK::Function>>& prescribed);

/// Put each named coordinate of `s` on its function at the state's time:
/// value and speed (user convention), e.g. the start of a tracked or prescribed
/// motion. Does not realize.
void setCoordinatesOnFunctions(const KneeModel& model, SimTK::State& s,
                               const std::map<std::string, std::shared_ptr<const SimTK::Function>>& functions);

/// The task's initial state: posture at t = 0, muscles in equilibrium (CMC's
/// initializeActivations then sets activations and settles the knee). With
/// `targets` (e.g. read from a motion file), each tracked coordinate starts at
/// its target's value and speed at t = 0 instead of the built-in sine's.
SimTK::State kneeFlexionTaskInitialState(const KneeModel& model, const KneeFlexionTaskOptions& o,
                                         const std::vector<MuscleCmcTarget>* targets = nullptr);

}  // namespace kneesim
