#pragma once
// ShankForceBalance: the forces on the shank and foot (the tibia and every body
// outboard of it) by source, per State, in the tibia frame, for the loading
// diagnostic (loading_shear_diagnostic.cpp).
//
// Sources: the study's loads and anything else unclassified ("load"), gravity,
// the patellar tendon bundles ("pt"), the other ligament bundles
// ("lig_other", and each bundle as "lig:<name>"), tibiofemoral contact
// ("contact", per plane "contact<i>"), the muscles ("muscles", each as
// "mus:<name>"; those crossing only the ankle cancel), and the shank's and
// foot's momentum rate ("ma", linear part; the rotational inertia of these
// bodies is left out of the moment). Each is (x, y, flex): force along the
// tibia's anterior (x) and superior (y) axes (N) and the moment about the tibia
// origin (N m, + = knee flexion, i.e. about -z_T). Newton: the sum of the
// sources' x and y equals ma's.
#include "kneesim/KneeModel.h"

#include <map>
#include <string>
#include <vector>

namespace kneesim {

struct ShankForceNames {
    std::string flexion, anterior, internalRotation, superiorPatella;
    std::vector<std::string> quadriceps;
};

struct ShankForceRow {
    double t = 0, flex_deg = 0;
    /// The tibia origin in the femur frame (the seed's knee translations, Chapter
    /// 3) and its displacement from the joint's full-extension translation along
    /// the tibia's own anterior and superior axes (mm).
    double tx_mm = 0, ty_mm = 0, apTibia_mm = 0, siTibia_mm = 0;
    double rot_deg = 0, pat_mm = 0;
    double quad_N = 0;       ///< sum of the quadriceps' tendon forces
    double pt_N = 0;         ///< sum of the patellar tendon bundles' tensions
    double ptAngle_deg = 0;  ///< central bundle's sagittal angle (PatellarTendonGeometry.h)
    std::map<std::string, SimTK::Vec3> f;
};

/// Realizes each state to Acceleration (CMC window-end states of `m`).
/// Whether body b is root or lies outboard of it (the shank and foot below the tibia).
bool isOutboardOf(const SimTK::SimbodyMatterSubsystem& matter, SimTK::MobilizedBodyIndex b,
                  SimTK::MobilizedBodyIndex root);

std::vector<ShankForceRow> shankForceBalance(KneeModel& m, std::vector<SimTK::State>& states,
                                             const ShankForceNames& names);

void writeShankForceCsv(const std::vector<ShankForceRow>& rows, const std::string& path);

/// Every 5th state: small-oscillation modes of the knee's free coordinates
/// (flexion and every other joint held) and the AP stiffness along the
/// anterior coordinate (CSV).
void writeKneeModes(const KneeModel& m, const std::vector<SimTK::State>& states, const ShankForceNames& names,
                    const std::string& path);

}  // namespace kneesim
