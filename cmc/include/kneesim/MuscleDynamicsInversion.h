#pragma once
// MuscleDynamicsInversion: CMC's step 4 (seed Appendix C; Thelen and Anderson
// 2006): the excitation that makes a Thelen (2003) musculotendon deliver a
// desired tendon force at the end of a control window, by inverting its
// contraction dynamics (Eqs 11-15) and its activation dynamics (Eqs 9-10).
//
//  1. Tendon: the desired force F* gives the tendon strain by inverting Eq 13,
//     hence the tendon length; the path length at t+T is extrapolated with the
//     current lengthening speed; the fiber length follows from the constant
//     fiber width h = LMopt sin(alpha0) (LM cos(alpha) = L - LT).
//  2. Contraction: the fiber must move from its current length to that length
//     in T: vM* = (LM* - LM) / T. Eqs 14-15 give the fiber velocity as a
//     function of activation at a given active fiber force; taken at the
//     window's midpoint (mean of the start and end fiber lengths and tendon
//     forces, the active force being FT/(Fmax cos(alpha)) - FPE, Eq 11), the
//     activation a* whose velocity is vM* is found by bisection (at a fixed force
//     the velocity falls monotonically with activation). a* is the window's mean
//     activation (midpoint rule: LM* - LM = T vM(a*, midpoint)).
//  3. Activation: with the Eq 10 time constant at the window's mean activation
//     held over the window, Eq 9 integrates to a(t) = u + (a0 - u) exp(-t/tau);
//     the excitation is the u whose mean activation over the window is a*,
//     clamped to [minimum activation, 1]. Targeting a* at the window's end
//     instead under-drives the fiber (tests/test_muscle_dynamics_inversion.cpp).
// Pure functions on plain numbers: no allocation, no model lookups (hot path,
// once per muscle per window).
#include "kneesim/ThelenMuscle.h"

namespace kneesim {

/// The muscle's state at the window's start (SI units).
struct MuscleWindowStart {
    double activation = 0;
    double fiberLength_m = 0;
    double pathLength_m = 0;
    double pathLengtheningSpeed_m_per_s = 0;
};

struct ExcitationSolution {
    double excitation = 0;        ///< in [minimumActivation, 1]
    double targetActivation = 0;  ///< a* (before the activation-dynamics step)
    double fiberLength_m = 0;     ///< LM* at the window's end
    double fiberVelocity_m_per_s = 0;
    bool saturated = false;       ///< u hit a bound short of a*: the force is out of reach in T
};

/// The tendon forces a muscle can reach at the window's end: with the
/// excitation at its floor and at 1 (CMC's bounds on the static optimization,
/// so it never asks for a force the muscle's dynamics cannot deliver in T).
struct ReachableForces {
    double min_N = 0, max_N = 0;
};
ReachableForces reachableTendonForces(const MuscleWindowStart& start, double window_s, const ThelenMuscleParams& p);
/// The tendon force at the window's end with mean activation aMean over it
/// (the inverse of steps 1-2; bisection on the force).
double tendonForceForMeanActivation(double aMean, const MuscleWindowStart& start, double window_s,
                                    const ThelenMuscleParams& p);
/// Mean activation over the window with excitation u held (Eq 9, tau of a0).
double meanActivationForExcitation(double a0, double u, double window_s, const ThelenMuscleParams& p);

/// Inverse of Eq 13: the tendon strain at normalised tendon force f >= 0.
double tendonStrainForNormalizedForce(double f, const ThelenMuscleParams& p);

/// Eq 14-15 solved for the force: the force-velocity multiplier fV (normalised
/// active fiber force over a f_L) at normalised fiber velocity vNorm (optimal
/// fiber lengths per second over Vmax) and activation a: in closed form on both
/// branches (shortening: (1 + V)/(1 - V/Af); lengthening:
/// (1 + k Flen)/(1 + k), k = V (2 + 2/Af)/(Flen - 1), V = vNorm/(0.25 + 0.75 a)),
/// clamped to [0, Flen].
double forceVelocityMultiplier(double vNorm, double a, const ThelenMuscleParams& p);

/// Steps 1-3 above. desiredTendonForce_N <= 0 asks for the minimum excitation.
ExcitationSolution excitationForTendonForce(double desiredTendonForce_N, const MuscleWindowStart& start,
                                            double window_s, const ThelenMuscleParams& p);

/// Eq 9 solved for u: the excitation that takes activation a0 to a1 in window_s.
double excitationForActivation(double a0, double a1, double window_s, const ThelenMuscleParams& p);
/// Step 3: the excitation whose mean activation over window_s is aMean.
double excitationForMeanActivation(double a0, double aMean, double window_s, const ThelenMuscleParams& p);

}  // namespace kneesim
