#include "kneesim/MuscleDynamicsInversion.h"

#include "kneesim/ThelenCurves.h"

#include <algorithm>
#include <cmath>

namespace kneesim {

double tendonStrainForNormalizedForce(double f, const ThelenMuscleParams& p) {
    if (f <= 0) return 0;
    const double eps0 = p.tendonStrainAtOneNormForce;
    const double etoe = thelen::tendonToeStrain(eps0), ktoe = p.tendonToeShape, ftoe = p.tendonToeForce;
    // Eq 13 inverted branch by branch (the curve is continuous at eps_toe).
    if (f <= ftoe) return etoe / ktoe * std::log1p(f * (std::exp(ktoe) - 1) / ftoe);
    return etoe + (f - ftoe) / thelen::tendonLinearStiffness(eps0);
}

double forceVelocityMultiplier(double vNorm, double a, const ThelenMuscleParams& p) {
    const double af = p.forceVelocityShape, flen = p.maxLengtheningForce;
    const double V = vNorm / (0.25 + 0.75 * std::clamp(a, p.minimumActivation, 1.0));
    double fv;
    if (V <= 0) {  // shortening (Eq 15, first branch); fV -> 0 at V = -1
        fv = (1 + V) / (1 - V / af);
    } else {  // lengthening (Eq 15, second branch); fV -> Flen as V grows
        const double k = V * (2 + 2 / af) / (flen - 1);
        fv = (1 + k * flen) / (1 + k);
    }
    return std::clamp(fv, 0.0, flen);
}

double excitationForActivation(double a0, double a1, double window_s, const ThelenMuscleParams& p) {
    const double amin = p.minimumActivation;
    a0 = std::clamp(a0, amin, 1.0);
    a1 = std::clamp(a1, amin, 1.0);
    // Eq 10's time constant depends on whether the muscle activates (u > a) or
    // deactivates (the sign of a1 - a0 for the u we look for) and on a itself,
    // taken at the window's mean activation (second-order accurate in T).
    const double tau = thelen::activationTimeConstant(a1 > a0 ? 1.0 : 0.0, 0.5 * (a0 + a1),
                                                      p.activationTimeConstant_s, p.deactivationTimeConstant_s);
    const double e = std::exp(-window_s / tau);
    return std::clamp((a1 - a0 * e) / (1 - e), amin, 1.0);  // Eq 9 integrated with tau held
}

double excitationForMeanActivation(double a0, double aMean, double window_s, const ThelenMuscleParams& p) {
    const double amin = p.minimumActivation;
    a0 = std::clamp(a0, amin, 1.0);
    aMean = std::clamp(aMean, amin, 1.0);
    const double tau = thelen::activationTimeConstant(aMean > a0 ? 1.0 : 0.0, 0.5 * (a0 + aMean),
                                                      p.activationTimeConstant_s, p.deactivationTimeConstant_s);
    // a(t) = u + (a0 - u) exp(-t/tau): its mean over [0, T] is u + (a0 - u) beta.
    const double beta = tau / window_s * (1 - std::exp(-window_s / tau));
    return std::clamp((aMean - a0 * beta) / (1 - beta), amin, 1.0);
}

ExcitationSolution excitationForTendonForce(double desiredTendonForce_N, const MuscleWindowStart& s,
                                            double T, const ThelenMuscleParams& p) {
    ExcitationSolution r;
    const double amin = p.minimumActivation, F0 = p.maxIsometricForce_N, LMopt = p.optimalFiberLength_m;
    const double width = LMopt * std::sin(p.pennationAtOptimal_rad);
    const double lmMin = std::max(0.01 * LMopt, width / std::sin(p.maximumPennation_rad));
    const double vmax = p.maxContractionVelocity_optPerS * LMopt;  // m/s
    // 1. Fiber length at the window's end that makes the tendon carry F*.
    const double f = std::max(0.0, desiredTendonForce_N / F0);
    const double LT = p.tendonSlackLength_m * (1 + tendonStrainForNormalizedForce(f, p));
    const double L1 = s.pathLength_m + s.pathLengtheningSpeed_m_per_s * T;
    const double along = std::max(L1 - LT, 0.0);
    const double LM = std::max(std::sqrt(along * along + width * width), lmMin);
    const double cosA = std::clamp(along / LM, 0.1, 1.0);
    const double vM = (LM - s.fiberLength_m) / T;
    r.fiberLength_m = LM;
    r.fiberVelocity_m_per_s = vM;
    // 2. The activation whose Eq 14 velocity at the needed force is vM. The
    // fiber's length and force change over the window: Eq 14 is taken at the
    // window's midpoint (mean of the start and end lengths and tendon forces),
    // so LM* - LM = T vM(a, midpoint) is the midpoint rule, not a forward Euler
    // step (which overshoots by the whole force change).
    const double alongStart = std::sqrt(std::max(s.fiberLength_m * s.fiberLength_m - width * width, 0.0));
    const double strainStart = (s.pathLength_m - alongStart) / p.tendonSlackLength_m - 1;
    const double fStart = thelen::tendonForce(strainStart, p.tendonStrainAtOneNormForce, p.tendonToeShape,
                                              p.tendonToeForce);
    const double lmMid = 0.5 * (LM + std::max(s.fiberLength_m, lmMin));
    const double alongMid = std::sqrt(std::max(lmMid * lmMid - width * width, 0.0));
    const double cosMid = std::clamp(alongMid / lmMid, 0.1, 1.0);
    const double lmN = lmMid / LMopt;
    const double fl = thelen::activeForceLength(lmN, p.activeShape);
    const double fmNeeded = 0.5 * (f + fStart) / cosMid -
                            thelen::passiveFiberForce(lmN, p.passiveStrainAtOneNormForce, p.passiveShape);
    const double vNorm = vM / vmax;
    (void)cosA;
    auto velocityAt = [&](double a) {
        return thelen::normalizedFiberVelocity(a, fl, fmNeeded, p.maxLengtheningForce, p.forceVelocityShape,
                                               p.fvExtrapolationThreshold);
    };
    double aStar;
    if (f <= 0 || fmNeeded <= 0) {
        aStar = amin;  // the passive fiber (or a slack tendon) already gives at least F*
    } else if (velocityAt(amin) <= vNorm) {
        aStar = amin;  // even the least activation lets the fiber shorten faster than needed
    } else if (velocityAt(1.0) >= vNorm) {
        aStar = 1.0;  // even full activation cannot hold the fiber back: out of reach
        r.saturated = true;
    } else {
        double lo = amin, hi = 1.0;  // velocityAt(lo) > vNorm > velocityAt(hi)
        for (int i = 0; i < 50 && hi - lo > 1e-10; ++i) {
            const double mid = 0.5 * (lo + hi);
            (velocityAt(mid) > vNorm ? lo : hi) = mid;
        }
        aStar = 0.5 * (lo + hi);
    }
    r.targetActivation = aStar;
    // 3. The excitation that brings the activation to a* by the window's end.
    r.excitation = excitationForMeanActivation(s.activation, aStar, T, p);
    if (r.excitation >= 1.0 - 1e-12 && aStar > s.activation) r.saturated = true;
    if (r.excitation <= amin + 1e-12 && aStar < s.activation) r.saturated = true;  // deactivation too slow
    return r;
}

}  // namespace kneesim
