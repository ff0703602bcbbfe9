#pragma once
// KneeFlexionTask: the seed's Chapter 4 dynamic simulation (the knee-flexion
// task imaged by Westphal et al. 2012), as a CMC setup on a lower-limb model:
//  - pelvis held with 90 deg posterior tilt (supine), hip flexion held at 20 deg
//    (the external support of the experimental rig);
//  - knee flexion tracked along a 0.5 Hz sine between 5 and 45 deg (the seed:
//    "oscillated between 5 and 45 deg"), starting at 5 deg;
//  - ankle tracked at a fixed angle, subtalar and metatarsophalangeal joints
//    held (the seed does not say; they carry no tracked motion);
//  - the other five tibiofemoral coordinates and the patella free (predicted);
//  - gravity only: the seed's elastic and inertial loads on the distal tibia
//    (Figure 33) are not built in; apply them as an external load series
//    (kneesim-cmc --external-load) where a time series will do.
// Ankle angle: the seed says "a desired fixed value (30 deg)" of dorsiflexion.
// At +30 deg (dorsiflexed) and 5 deg knee flexion the gastrocnemii of Table 25
// are stretched to 2000 N of passive force, which no dorsiflexor can hold; a
// relaxed supine foot rests plantarflexed, so the default is -30 deg
// (plantarflexion 30 deg), and it is a parameter.
#include "kneesim/KneeModel.h"
#include "kneesim/MuscleCmc.h"

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace kneesim {

struct KneeFlexionTaskOptions {
    double minFlexion_deg = 5, maxFlexion_deg = 45, frequency_Hz = 0.5;
    double hipFlexion_deg = 20, pelvisTilt_deg = 90, ankleAngle_deg = -30;
    double kneeKp = 100, kneeKv = 20;
    /// The foot is light (1.5 kg) and its muscles strong: a 1 % error in the
    /// soleus force the window delivers is ~1 N m, ~100 rad/s^2. With the knee's
    /// gains (omega = 10 rad/s) that bias leaves the ankle 8-15 deg off; a loop
    /// four times stiffer, still critically damped (omega = 20 rad/s), holds it
    /// within 3 deg (mean 0.8 deg).
    double ankleKp = 400, ankleKv = 40;
    double reserveOptimalForce_Nm = 1.0;  ///< 0: no reserves
    /// Coordinates of the held joints (pelvis_*, hip_*, subtalar_angle,
    /// mtp_angle) that follow these functions of time (user convention, rad or
    /// m) instead of being held, e.g. a hip flexion from an experiment.
    std::map<std::string, std::shared_ptr<const SimTK::Function>> prescribed;
};

/// Knee flexion (deg) of the task at time t (s): a sine starting at the minimum.
double kneeFlexionTaskTarget_deg(const KneeFlexionTaskOptions& o, double t_s);

/// Holds (or prescribes, see KneeFlexionTaskOptions::prescribed) the pelvis,
/// hip, subtalar and mtp coordinates of `model` (call before making states)
/// and returns the CMC targets (knee_flexion, ankle_angle). Throws InputError if
/// the model lacks those bodies or coordinates, or a prescribed name is not a
/// coordinate of those joints.
std::vector<MuscleCmcTarget> setUpKneeFlexionTask(KneeModel& model, const KneeFlexionTaskOptions& o);

/// The task's initial state: posture at t = 0, muscles in equilibrium (CMC's
/// initializeActivations then sets activations and settles the knee). With
/// `targets` (e.g. read from a motion file), each tracked coordinate starts at
/// its target's value and speed at t = 0 instead of the built-in sine's.
SimTK::State kneeFlexionTaskInitialState(const KneeModel& model, const KneeFlexionTaskOptions& o,
                                         const std::vector<MuscleCmcTarget>* targets = nullptr);

}  // namespace kneesim
