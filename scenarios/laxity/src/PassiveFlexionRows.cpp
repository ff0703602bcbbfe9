#include "PassiveFlexionRows.h"

#include "kneesim/LigamentSet.h"
#include "kneesim/PatellarTendonGeometry.h"
#include "kneesim/TibiofemoralJoint.h"

namespace kneesim {

namespace {
constexpr double kDeg = 57.29577951308232;  // degrees per radian
}

PassiveFlexionRows::PassiveFlexionRows(const KneeModel& model, const std::vector<std::string>& trackedBundles,
                                       PassiveFlexionResult& res)
    : model_(model),
      res_(res),
      acl_(trackedAttachmentBundle(model.ligaments(), trackedBundles)),
      tendon_(model.hasTibiofemoralJoint() ? centralPatellarTendonBundle(model) : -1) {
    res_.aclPointBundle = acl_ >= 0 ? model_.ligaments()->getBundle(acl_).name : "";
}

std::vector<std::string> PassiveFlexionRows::labels() const {
    std::vector<std::string> labels = {"knee_flexion_deg",
                                       "knee_adduction_deg",
                                       "knee_internal_rotation_deg",
                                       "knee_tx_mm",
                                       "knee_ty_mm",
                                       "knee_tz_mm",
                                       "patella_ty_mm",
                                       "acl_tibial_point_dx_mm",
                                       "acl_tibial_point_dy_mm",
                                       "acl_tibial_point_dz_mm"};
    if (tendon_ >= 0) {
        labels.push_back("patellar_tendon_angle_deg");
        labels.push_back("patellar_tendon_length_mm");
    }
    const LigamentSet* ligs = model_.ligaments();
    for (int i = 0; ligs && i < ligs->getNumBundles(); ++i) labels.push_back(ligs->getBundle(i).name + "_strain");
    return labels;
}

void PassiveFlexionRows::setReference(const SimTK::State& s) {
    if (acl_ < 0) return;
    acl0_ = model_.body(model_.tibiaBodyName())
                .findStationLocationInGround(s, model_.ligaments()->getBundle(acl_).insertion_B);
}

std::vector<double> PassiveFlexionRows::row(const SimTK::State& s) {
    const LigamentSet* ligs = model_.ligaments();
    const TibiofemoralCoordinates c = TibiofemoralJoint::getCoordinates(s, model_.tibiofemoral());
    SimTK::Vec3 d(0);
    if (acl_ >= 0)
        d = 1000 *
            (model_.body(model_.tibiaBodyName()).findStationLocationInGround(s, ligs->getBundle(acl_).insertion_B) -
             acl0_);
    std::vector<double> row = {c.flexion_rad * kDeg,
                               c.adduction_rad * kDeg,
                               c.internalRotation_rad * kDeg,
                               1000 * c.translation_m[0],
                               1000 * c.translation_m[1],
                               1000 * c.translation_m[2],
                               model_.hasPatellofemoralJoint() ? 1000 * model_.patellaTy(s) : 0.0,
                               d[0],
                               d[1],
                               d[2]};
    if (tendon_ >= 0) {
        const PatellarTendonGeometry g = patellarTendonGeometry(model_, tendon_, s);
        row.push_back(g.sagittalAngle_rad * kDeg);
        row.push_back(1000 * g.length_m);
    }
    for (int i = 0; ligs && i < ligs->getNumBundles(); ++i) {
        const double e = ligs->getStrain(s, i);
        row.push_back(e);
        if (e > res_.maxStrain) {
            res_.maxStrain = e;
            res_.maxStrainBundle = ligs->getBundle(i).name;
            res_.maxStrainFlexion_deg = c.flexion_rad * kDeg;
        }
    }
    return row;
}

}  // namespace kneesim
