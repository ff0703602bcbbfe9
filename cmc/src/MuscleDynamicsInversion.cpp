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

namespace {
// The window's fiber kinematics for a tendon force F* at its end (steps 1-2):
// LM* and the velocity vM* = (LM* - LM)/T it implies, and Eq 14's velocity at
// the window's midpoint as a function of the mean activation.
struct WindowFiber {
    const ThelenMuscleParams& p;
    const MuscleWindowStart& s;
    double T, width, lmMin, vmax, fStart, startLM;
    WindowFiber(const ThelenMuscleParams& p_, const MuscleWindowStart& s_, double T_) : p(p_), s(s_), T(T_) {
        const double LMopt = p.optimalFiberLength_m;
        width = LMopt * std::sin(p.pennationAtOptimal_rad);
        lmMin = std::max(0.01 * LMopt, width / std::sin(p.maximumPennation_rad));
        vmax = p.maxContractionVelocity_optPerS * LMopt;  // m/s
        startLM = std::max(s.fiberLength_m, lmMin);
        const double alongStart = std::sqrt(std::max(startLM * startLM - width * width, 0.0));
        const double strainStart = (s.pathLength_m - alongStart) / p.tendonSlackLength_m - 1;
        fStart = thelen::tendonForce(strainStart, p.tendonStrainAtOneNormForce, p.tendonToeShape, p.tendonToeForce);
    }
    // For normalised end force f: fiber length at the end, required normalised
    // velocity, and the midpoint quantities Eq 14 needs.
    struct Mid {
        double lmEnd, vNeeded, fl, fmActive;
    };
    Mid at(double f) const {
        const double LT = p.tendonSlackLength_m * (1 + tendonStrainForNormalizedForce(f, p));
        const double L1 = s.pathLength_m + s.pathLengtheningSpeed_m_per_s * T;
        const double along = std::max(L1 - LT, 0.0);
        Mid m;
        m.lmEnd = std::max(std::sqrt(along * along + width * width), lmMin);
        m.vNeeded = (m.lmEnd - s.fiberLength_m) / T / vmax;
        const double lmMid = 0.5 * (m.lmEnd + startLM);
        const double alongMid = std::sqrt(std::max(lmMid * lmMid - width * width, 0.0));
        const double cosMid = std::clamp(alongMid / lmMid, 0.1, 1.0);
        const double lmN = lmMid / p.optimalFiberLength_m;
        m.fl = thelen::activeForceLength(lmN, p.activeShape);
        m.fmActive = 0.5 * (f + fStart) / cosMid -
                     thelen::passiveFiberForce(lmN, p.passiveStrainAtOneNormForce, p.passiveShape);
        return m;
    }
    double velocity(double a, const Mid& m) const {
        return thelen::normalizedFiberVelocity(a, m.fl, m.fmActive, p.maxLengtheningForce, p.forceVelocityShape,
                                               p.fvExtrapolationThreshold);
    }
};
}  // namespace

double tendonForceForMeanActivation(double aMean, const MuscleWindowStart& s, double T, const ThelenMuscleParams& p) {
    const WindowFiber w(p, s, T);
    // g(f) = Eq 14 velocity - needed velocity rises with f (a longer tendon
    // needs a shorter fiber, and a larger force slows shortening).
    auto g = [&](double f) {
        const WindowFiber::Mid m = w.at(f);
        return w.velocity(aMean, m) - m.vNeeded;
    };
    double lo = 0, hi = 2.0;  // normalised; Flen = 1.8 bounds the fiber's force
    if (g(lo) >= 0) return 0;  // slack or passive: no force to deliver
    if (g(hi) <= 0) return hi * p.maxIsometricForce_N;
    for (int i = 0; i < 60 && hi - lo > 1e-10; ++i) {
        const double mid = 0.5 * (lo + hi);
        (g(mid) < 0 ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi) * p.maxIsometricForce_N;
}

double meanActivationForExcitation(double a0, double u, double window_s, const ThelenMuscleParams& p) {
    const double amin = p.minimumActivation;
    a0 = std::clamp(a0, amin, 1.0);
    u = std::clamp(u, amin, 1.0);
    // tau at the start's activation (the mean is not known before this step).
    const double tau = thelen::activationTimeConstant(u, a0, p.activationTimeConstant_s, p.deactivationTimeConstant_s);
    const double beta = tau / window_s * (1 - std::exp(-window_s / tau));
    return u + (a0 - u) * beta;
}

ReachableForces reachableTendonForces(const MuscleWindowStart& s, double T, const ThelenMuscleParams& p) {
    ReachableForces r;
    r.min_N = tendonForceForMeanActivation(meanActivationForExcitation(s.activation, p.minimumActivation, T, p), s, T, p);
    r.max_N = tendonForceForMeanActivation(meanActivationForExcitation(s.activation, 1.0, T, p), s, T, p);
    return r;
}

ExcitationSolution excitationForTendonForce(double desiredTendonForce_N, const MuscleWindowStart& s,
                                            double T, const ThelenMuscleParams& p) {
    ExcitationSolution r;
    const double amin = p.minimumActivation;
    const WindowFiber w(p, s, T);
    // 1. Fiber length at the window's end that makes the tendon carry F*.
    const double f = std::max(0.0, desiredTendonForce_N / p.maxIsometricForce_N);
    const WindowFiber::Mid mid = w.at(f);
    r.fiberLength_m = mid.lmEnd;
    r.fiberVelocity_m_per_s = mid.vNeeded * w.vmax;
    // 2. The mean activation whose Eq 14 velocity at the window's midpoint is
    // the needed one (midpoint rule: LM* - LM = T vM(a, midpoint); a forward
    // Euler step would overshoot by the whole force change).
    const double vNorm = mid.vNeeded;
    auto velocityAt = [&](double a) { return w.velocity(a, mid); };
    const double fmNeeded = mid.fmActive;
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
            const double am = 0.5 * (lo + hi);
            (velocityAt(am) > vNorm ? lo : hi) = am;
        }
        aStar = 0.5 * (lo + hi);
    }
    r.targetActivation = aStar;
    // 3. The excitation whose activation averages a* over the window.
    r.excitation = excitationForMeanActivation(s.activation, aStar, T, p);
    if (r.excitation >= 1.0 - 1e-12 && aStar > s.activation) r.saturated = true;
    if (r.excitation <= amin + 1e-12 && aStar < s.activation) r.saturated = true;  // deactivation too slow
    return r;
}

}  // namespace kneesim
