// pt_moment_arm_passive: prints the patellar tendon moment arm of the unloaded
// knee along its quasi-static passive flexion path every 15 deg, 0-90 deg, and
// its decomposition (PassiveTendonMomentArm.h; figures in
// docs/investigations/loading_anterior_shift.md, "The extensor lever").
// Usage: pt_moment_arm_passive STUDY_FILE [POINT_X_M POINT_Y_M]
// (the point, femur frame, e.g. the posterior-condyle centres' midpoint; its
// arm is printed as arm_pt).
#include "PassiveTendonMomentArm.h"
#include "kneesim/LaxityStudy.h"
#include "kneesim/ModelFile.h"

#include <cstdio>
#include <string>

using namespace kneesim;

int main(int argc, char** argv) {
    if (argc != 2 && argc != 4) {
        std::fprintf(stderr, "usage: %s STUDY_FILE [POINT_X_M POINT_Y_M]\n", argv[0]);
        return 2;
    }
    const LaxityStudy study = loadLaxityStudy(argv[1]);
    const LaxityRig rig(prepareLaxitySpec(loadModelSpec(study.modelFile), study.conditions, argv[1]));
    const SimTK::Vec3 point = argc == 4 ? SimTK::Vec3(std::stod(argv[2]), std::stod(argv[3]), 0) : SimTK::Vec3(NAN);
    const PassiveTendonArmResult r =
        passiveTendonMomentArms(rig, study.options, {0, 15, 30, 45, 60, 75, 90}, 2.5, point);
    if (!r.ok) {
        std::fprintf(stderr, "%s\n", r.failure.c_str());
        return 1;
    }
    std::printf(
        "theta arm_fha arm_cp arm_pt (mm) | patella_x _y (F, mm) | tib_end_x _y (F) tib_end_x _y (T) | line_deg (F) "
        "(T) | tension_N | fha_x _y (F, z=0) | contact_x _y (F)\n");
    for (const PassiveTendonArm& a : r.arms)
        std::printf(
            "%3.0f %6.1f %6.1f %6.1f | %6.1f %6.1f | %6.1f %6.1f %6.1f %6.1f | %5.1f %5.1f | %5.1f | %6.1f %6.1f | "
            "%6.1f %6.1f\n",
            a.flexion_deg, 1e3 * a.armFha_m, 1e3 * a.armContact_m, 1e3 * a.armPoint_m, 1e3 * a.patellaOrigin_F[0],
            1e3 * a.patellaOrigin_F[1], 1e3 * a.tibialEnd_F[0], 1e3 * a.tibialEnd_F[1], 1e3 * a.tibialEnd_T[0],
            1e3 * a.tibialEnd_T[1], a.lineAngle_F_deg, a.lineAngle_T_deg, a.tension_N, 1e3 * a.fhaIntersection_F[0],
            1e3 * a.fhaIntersection_F[1], 1e3 * a.contactPoint_F[0], 1e3 * a.contactPoint_F[1]);
    return 0;
}
