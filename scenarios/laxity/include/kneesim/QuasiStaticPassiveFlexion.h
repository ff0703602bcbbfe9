#pragma once
// Passive flexion as a quasi-static path: at each flexion
// angle from 0 to LaxityOptions::passiveMaxFlexion_deg in steps of
// passiveStep_deg (and the maximum itself when it is off that grid), the
// zero-load equilibrium of every free coordinate (the five secondary
// tibiofemoral ones and the patella), by continuation from the previous angle.
// This is what the seed's cadaver rig measures ("the model settled at an
// equilibrium position") without the dynamics of a prescribed-in-time sweep:
// LaxityRig::runPassiveFlexion integrates the free coordinates with no damping
// at all (the seed's contact and ligaments have none), so the tibia rings
// around the equilibrium path as the flexion drives it, which shows as a
// sample-to-sample wiggle of up to ~1 mm.
// The columns of LaxityRig::runPassiveFlexion's table, then per plateau plane
// contact_<plane>_force_N and _cop_{x,y,z}_mm (centre of pressure, tibia frame;
// NaN where a plateau carries nothing); the time column is the flexion angle in
// degrees (one row per angle, flexing only). The tracked ACL point is the
// study's (trackedAttachmentBundle with passiveTrackedBundles).
#include "kneesim/LaxityProtocol.h"

namespace kneesim {

/// `stop` is polled before every angle (an interrupted path keeps the angles
/// solved so far, flagged).
/// @throws std::invalid_argument for a non-positive step or a maximum outside (0, 120] deg.
PassiveFlexionResult runQuasiStaticPassiveFlexion(const LaxityRig& rig, const LaxityOptions& options,
                                                  StopToken stop = {});

/// runQuasiStaticPassiveFlexion or LaxityRig::runPassiveFlexion, as
/// options.passivePath says.
PassiveFlexionResult runPassiveFlexionPath(const LaxityRig& rig, const LaxityOptions& options, StopToken stop = {});

}  // namespace kneesim
