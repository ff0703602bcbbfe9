#pragma once
// The passive-flexion table's columns and rows, shared by the dynamic sweep
// (LaxityRig::runPassiveFlexion) and the quasi-static path
// (runQuasiStaticPassiveFlexion): the secondary knee coordinates (deg, mm), the
// patella's height, the tracked ACL tibial attachment's displacement from a
// reference state (mm, ground frame = femur frame in the rig), the central
// patellar tendon's sagittal angle (deg, + = pulling the tibia anteriorly) and
// length (mm; PatellarTendonGeometry.h; a 6-dof knee with a tendon only), and every bundle's
// strain, the largest of which is kept in the result.
#include "kneesim/KneeModel.h"
#include "kneesim/LaxityProtocol.h"

#include <string>
#include <vector>

namespace kneesim {

class PassiveFlexionRows {
public:
    /// Picks the tracked attachment (trackedAttachmentBundle) and names it in `res`.
    PassiveFlexionRows(const KneeModel& model, const std::vector<std::string>& trackedBundles,
                       PassiveFlexionResult& res);

    std::vector<std::string> labels() const;
    /// The state (realized to Position) the ACL point's displacement is measured from.
    void setReference(const SimTK::State& s);
    /// One row for a state realized to Position; updates the result's maximum strain.
    std::vector<double> row(const SimTK::State& s);

private:
    const KneeModel& model_;
    PassiveFlexionResult& res_;
    int acl_ = -1;     ///< bundle index of the tracked attachment; -1: none
    int tendon_ = -1;  ///< central patellar tendon bundle; -1: no columns for it
    SimTK::Vec3 acl0_{0};
};

}  // namespace kneesim
