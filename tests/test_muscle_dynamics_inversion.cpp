// MuscleDynamicsInversion (CMC step 4): each inverse against the forward curve
// it inverts (ThelenCurves), and the whole chain against the real forward
// dynamics of a ThelenMuscle force element integrated by Simbody: excitations
// computed window by window drive the tendon force to the requested value.
#include "kneesim/MuscleDynamicsInversion.h"
#include "kneesim/ThelenCurves.h"

#include <gtest/gtest.h>

#include <Simbody.h>

#include <cmath>

using namespace SimTK;
using namespace kneesim;

namespace {
ThelenMuscleParams vastusLateralis() {  // seed Table 5 with the Appendix B constants
    ThelenMuscleParams p;
    p.name = "vas_lat";
    p.maxIsometricForce_N = 1871;
    p.optimalFiberLength_m = 0.084;
    p.tendonSlackLength_m = 0.157;
    p.pennationAtOptimal_rad = 5 * Pi / 180;
    return p;
}

// One muscle from a ground point to a heavy body on a slider along the path:
// the body keeps its speed whatever the muscle pulls (1e9 kg), so the path
// length is L0 + v t.
struct SliderRig {
    MultibodySystem sys;
    SimbodyMatterSubsystem matter{sys};
    GeneralForceSubsystem forces{sys};
    MobilizedBody::Slider body;
    ThelenMuscle muscle;
    State s;
    SliderRig(const ThelenMuscleParams& p, double pathLength_m, double speed_m_per_s) {
        // Slider along ground x; the muscle runs along -x from the body to ground.
        body = MobilizedBody::Slider(matter.Ground(), Transform(), Body::Rigid(MassProperties(1e9, Vec3(0), UnitInertia(1))),
                                     Transform());
        MusclePath path({{GroundIndex, Vec3(-pathLength_m, 0, 0)}, {body.getMobilizedBodyIndex(), Vec3(0)}});
        muscle = ThelenMuscle(forces, matter, p, path);
        s = sys.realizeTopology();
        body.setOneU(s, 0, speed_m_per_s);
        sys.realize(s, Stage::Position);
    }
    MuscleWindowStart start() {
        sys.realize(s, Stage::Velocity);
        return {muscle.getActivation(s), muscle.getFiberLength(s), muscle.getPathLength(s),
                muscle.getLengtheningSpeed(s)};
    }
    void stepWindow(double u, double T) {
        muscle.setExcitation(s, u);
        RungeKuttaMersonIntegrator integ(sys);
        integ.setAccuracy(1e-8);
        integ.initialize(s);
        while (integ.getTime() < s.getTime() + T - 1e-12) integ.stepTo(s.getTime() + T);
        s = integ.getState();
        sys.realize(s, Stage::Velocity);
    }
};

double l0(const ThelenMuscleParams& p) {  // a path with the fibers near optimal length
    return p.tendonSlackLength_m * 1.02 + p.optimalFiberLength_m * std::cos(p.pennationAtOptimal_rad);
}
}  // namespace

TEST(MuscleDynamicsInversion, TendonStrainInvertsEq13OnBothBranches) {
    const ThelenMuscleParams p = vastusLateralis();
    for (double f : {0.0, 1e-4, 0.05, 0.2, 0.33, 0.34, 0.8, 1.0, 1.6}) {
        const double eps = tendonStrainForNormalizedForce(f, p);
        EXPECT_NEAR(thelen::tendonForce(eps, p.tendonStrainAtOneNormForce, p.tendonToeShape, p.tendonToeForce), f,
                    1e-12)
            << "f = " << f;
    }
    EXPECT_EQ(tendonStrainForNormalizedForce(-1.0, p), 0.0);
}

TEST(MuscleDynamicsInversion, ForceVelocityMultiplierInvertsEqs14And15) {
    const ThelenMuscleParams p = vastusLateralis();
    EXPECT_NEAR(forceVelocityMultiplier(0.0, 0.5, p), 1.0, 1e-14);        // isometric
    EXPECT_NEAR(forceVelocityMultiplier(-0.625, 0.5, p), 0.0, 1e-12);     // Vmax (0.25 + 0.75 a) shortening
    EXPECT_LT(forceVelocityMultiplier(10.0, 1.0, p), p.maxLengtheningForce);
    for (double a : {0.05, 0.3, 1.0})
        for (double fl : {0.6, 1.0})
            for (double v : {-0.5, -0.1, -0.01, 0.01, 0.05, 0.2}) {
                const double fv = forceVelocityMultiplier(v, a, p);
                if (fv <= 0 || fv > p.fvExtrapolationThreshold * p.maxLengtheningForce) continue;  // clamped or extrapolated
                const double back = thelen::normalizedFiberVelocity(a, fl, a * fl * fv, p.maxLengtheningForce,
                                                                    p.forceVelocityShape, p.fvExtrapolationThreshold);
                EXPECT_NEAR(back, v, 1e-12) << "a " << a << " fl " << fl << " v " << v;
            }
}

TEST(MuscleDynamicsInversion, ExcitationReachesTheTargetActivationOfEq9) {
    const ThelenMuscleParams p = vastusLateralis();
    const double T = 0.01;
    for (double a0 : {0.02, 0.2, 0.6})
        for (double a1 : {0.05, 0.25, 0.5}) {
            const double u = excitationForActivation(a0, a1, T, p);
            if (u <= p.minimumActivation || u >= 1) continue;  // out of reach in one window
            // Independent: RK4 on Eq 9-10 with u held.
            double a = a0;
            const int n = 1000;
            const double h = T / n;
            auto f = [&](double x) {
                return thelen::activationDerivative(u, x, p.activationTimeConstant_s, p.deactivationTimeConstant_s,
                                                    p.minimumActivation);
            };
            for (int i = 0; i < n; ++i) {
                const double k1 = f(a), k2 = f(a + h / 2 * k1), k3 = f(a + h / 2 * k2), k4 = f(a + h * k3);
                a += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
            }
            // tau is held at the mean activation: 3 % of the change.
            EXPECT_NEAR(a, a1, 0.03 * std::abs(a1 - a0) + 1e-9) << "a0 " << a0 << " a1 " << a1 << " u " << u;
        }
    EXPECT_EQ(excitationForActivation(0.1, 1.0, 0.001, p), 1.0);  // saturates
    EXPECT_EQ(excitationForActivation(0.9, 0.01, 0.001, p), p.minimumActivation);
}

// The chain against the real forward dynamics: windows of 10 ms, each with the
// excitation that the inversion says delivers F* at its end.
struct Tracking {
    double afterOneWindow_N = 0, start_N = 0, final_N = 0;
};
Tracking trackConstantForce(double speed_m_per_s, double targetForce_N, int windows, double startActivation) {
    const ThelenMuscleParams p = vastusLateralis();
    SliderRig rig(p, l0(p), speed_m_per_s);
    rig.muscle.setActivation(rig.s, startActivation);
    rig.muscle.equilibrate(rig.s);
    const double T = 0.01;
    Tracking r;
    r.start_N = rig.muscle.getTendonForce(rig.s);
    for (int w = 0; w < windows; ++w) {
        const ExcitationSolution e = excitationForTendonForce(targetForce_N, rig.start(), T, p);
        rig.stepWindow(e.excitation, T);
        if (w == 0) r.afterOneWindow_N = rig.muscle.getTendonForce(rig.s);
    }
    r.final_N = rig.muscle.getTendonForce(rig.s);
    return r;
}

TEST(MuscleDynamicsInversion, WindowByWindowExcitationsDeliverTheRequestedForce) {
    // A large step (100 N -> 600 N, out of reach in one window: the excitation
    // saturates) settles on the request; isometric, lengthening, shortening.
    for (double v : {0.0, 0.05, -0.05}) {
        const double target = v < 0 ? 300.0 : 600.0;
        const Tracking r = trackConstantForce(v, target, 40, 0.05);
        EXPECT_NEAR(r.final_N, target, 0.02 * target) << "speed " << v;
    }
}

TEST(MuscleDynamicsInversion, AReachableChangeIsMetInOneWindow) {
    // From an active, isometric muscle, +15 % of its force in one 10 ms window:
    // the forward dynamics lands within a quarter of the change (the inversion
    // holds tau and takes Eq 14 at the window's midpoint).
    const Tracking probe = trackConstantForce(0.0, 1.0, 0, 0.3);  // the start force only
    const double up = probe.start_N * 1.15;
    const Tracking r = trackConstantForce(0.0, up, 1, 0.3);
    EXPECT_NEAR(r.afterOneWindow_N, up, 0.25 * (up - r.start_N));
    // -5 % is out of reach (tau_deact = 50 ms): the solution says so, asks for
    // the floor excitation, and the force falls.
    const double down = probe.start_N * 0.95;
    const ThelenMuscleParams p = vastusLateralis();
    SliderRig rig(p, l0(p), 0.0);
    rig.muscle.setActivation(rig.s, 0.3);
    rig.muscle.equilibrate(rig.s);
    const ExcitationSolution e = excitationForTendonForce(down, rig.start(), 0.01, p);
    EXPECT_TRUE(e.saturated);
    EXPECT_EQ(e.excitation, p.minimumActivation);
    EXPECT_LT(trackConstantForce(0.0, down, 1, 0.3).afterOneWindow_N, probe.start_N);
}

TEST(MuscleDynamicsInversion, UnreachableForcesSaturateAndZeroForceGivesTheFloor) {
    const ThelenMuscleParams p = vastusLateralis();
    SliderRig rig(p, l0(p), 0.0);
    rig.muscle.setActivation(rig.s, 0.05);
    rig.muscle.equilibrate(rig.s);
    const ExcitationSolution big = excitationForTendonForce(5 * p.maxIsometricForce_N, rig.start(), 0.01, p);
    EXPECT_TRUE(big.saturated);
    EXPECT_EQ(big.excitation, 1.0);
    const ExcitationSolution none = excitationForTendonForce(0.0, rig.start(), 0.01, p);
    EXPECT_EQ(none.excitation, p.minimumActivation);
}
