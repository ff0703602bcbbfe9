#pragma once
// integrateOverWindow: CMC's forward step (step 5 of both controllers): the
// system integrated from the state's time to t1 with the controls in the State
// held, by a fresh RK-Merson integrator (the controls changed discretely at the
// window's start). `s` becomes the state at t1. An integrator failure becomes
// a CmcError with the time it reached.
#include "kneesim/CmcError.h"

#include <simbody/Simbody.h>

namespace kneesim {

struct WindowIntegrationCounts {
    long long realizations = 0, stepsTaken = 0, stepsAttempted = 0, errorTestFailures = 0;
};

WindowIntegrationCounts integrateOverWindow(const SimTK::MultibodySystem& system, SimTK::State& s, double t1,
                                            double accuracy);

}  // namespace kneesim
