#pragma once
// GaitTask: the seed's Chapter 5 gait simulation as a CMC set-up on a
// lower-limb model (the numbers and names are the study file's,
// models/studies/gait.toml; GaitStudy.h reads it and the trial):
//  - the tracked coordinates (hip, knee and ankle flexion) get CMC targets:
//    value, speed and acceleration of the trial's (filtered) spline;
//  - the prescribed ones (pelvis, non-sagittal hip, subtalar, mtp) follow the
//    trial's functions of time (KneeFlexionTask.h prescribeCoordinates);
//  - every other coordinate is free: the 6-dof knee's five secondary
//    tibiofemoral coordinates and the patella move under muscle, ligament and
//    contact forces (the kinematic knee's follow its coupling table);
//  - the ground reaction of the modelled foot is an ExternalLoadSeries on the
//    model's foot body, added by the study (GaitStudy.cpp).
// Nothing here knows a model's or a trial's names.
#include "kneesim/KneeModel.h"
#include "kneesim/MuscleCmc.h"

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace kneesim {

struct GaitTrackedCoordinate {
    std::string coordinate;
    double kp = 0, kv = 0;  ///< Eq 17 gains (1/s^2, 1/s), > 0
};

struct GaitTaskOptions {
    std::vector<GaitTrackedCoordinate> tracked;
    std::vector<std::string> prescribed;
    /// Model coordinate -> its trial function of time (user convention, rad or
    /// m, C2); must hold every tracked and prescribed coordinate.
    std::map<std::string, std::shared_ptr<const SimTK::Function>> trajectories;
    double reserveOptimalForce_Nm = 0;  ///< 0: no reserves
    std::string origin;                 ///< names the options in errors (the study file)
};

/// Prescribes the prescribed coordinates of `model` (call before making
/// states) and returns the CMC targets, in `tracked` order. InputError (naming
/// `origin` or the model file) for a coordinate the model lacks, one both
/// tracked and prescribed, a missing trajectory, non-positive gains.
std::vector<MuscleCmcTarget> setUpGaitTask(KneeModel& model, const GaitTaskOptions& o);

/// The task's initial state at time t0_s: every tracked and prescribed
/// coordinate on its trajectory (value and speed), the others at the model's
/// defaults, muscles in equilibrium (CMC's initializeActivations then sets the
/// activations and settles the knee).
SimTK::State gaitTaskInitialState(const KneeModel& model, const GaitTaskOptions& o, double t0_s);

}  // namespace kneesim
