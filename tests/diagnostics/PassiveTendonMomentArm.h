#pragma once
// PassiveTendonMomentArm: the patellar tendon moment arm of the unloaded knee
// along its quasi-static passive flexion path (a LaxityRig: the laxity study's
// cadaver-like conditions), and the geometry that sets it (the loading study's anterior shift).
//
// At each requested flexion theta: the FHA (Spoor & Veldpaus 1980,
// FiniteHelicalAxis.h) of the tibia in the femur from the equilibrium at
// theta - h to theta + h (0 -> 2h at theta = 0; h = 2.5 deg gives the seed's
// 5 deg step centred on theta), the tendon's line of action the resultant of
// its bundles' tensions at theta (MomentArmAboutAxis.h; the passive vastii
// keep the tendon taut, ~25-40 N), and
//   - armFha_m: seed Eq 8 about that FHA;
//   - armContact_m: the line's sagittal (femur x-y) distance from the
//     tibiofemoral contact point (the plateaus' force-weighted mean centre of
//     pressure), the definition of most cadaver and radiograph studies;
//   - armPoint_m: the same from a given femur-frame point (e.g. the
//     posterior-condyle centres' midpoint), NaN when none is given.
// Equilibria are solved by continuation every h from 0 (LaxityRig::solveNeutral).
#include "kneesim/LaxityProtocol.h"

#include <SimTKcommon.h>

#include <string>
#include <vector>

namespace kneesim {

struct PassiveTendonArm {
    double flexion_deg = 0;
    double armFha_m = 0, armContact_m = 0, armPoint_m = 0;
    SimTK::Vec3 patellaOrigin_F{0};              ///< patella frame origin, femur frame
    SimTK::Vec3 tibialEnd_F{0}, tibialEnd_T{0};  ///< the line's point nearest the bundles' mean tibial attachment
    double lineAngle_F_deg = 0;        ///< sagittal angle of the line from the femur's y axis (+ = top anterior)
    double lineAngle_T_deg = 0;        ///< the same from the tibia's y axis
    double tension_N = 0;              ///< sum of the bundles' tensions
    SimTK::Vec3 fhaIntersection_F{0};  ///< the FHA's intersection with the femoral x-y plane
    SimTK::Vec3 contactPoint_F{0};
};

struct PassiveTendonArmResult {
    bool ok = false;
    std::string failure;
    std::vector<PassiveTendonArm> arms;
};

/// angles_deg: multiples of halfStep_deg in [0, max]; point_F: NaN for none.
PassiveTendonArmResult passiveTendonMomentArms(const LaxityRig& rig, const LaxityOptions& options,
                                               const std::vector<double>& angles_deg, double halfStep_deg = 2.5,
                                               const SimTK::Vec3& point_F = SimTK::Vec3(NAN));

}  // namespace kneesim
