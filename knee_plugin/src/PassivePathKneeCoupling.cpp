#include "kneesim/PassivePathKneeCoupling.h"

#include "kneesim/NaturalCubicSpline.h"
#include "kneesim/TibiofemoralJoint.h"

#include <utility>
#include <vector>

namespace kneesim {
namespace {

using SimTK::Array_;
using SimTK::ConstrainedBodyIndex;
using SimTK::ConstrainedMobilizerIndex;
using SimTK::ConstrainedUIndex;
using SimTK::MobilizerQIndex;
using SimTK::MobilizerUIndex;
using SimTK::Real;
using SimTK::SpatialVec;

/// One coupled speed: mobilizer, its u, and q_i(extension) from the table.
struct CoupledSpeed {
    ConstrainedMobilizerIndex mobilizer;
    MobilizerUIndex u;
    NaturalCubicSpline ofExtension;
};

class Implementation : public SimTK::Constraint::Custom::Implementation {
public:
    Implementation(SimTK::SimbodyMatterSubsystem& matter, const SimTK::MobilizedBody& tibia,
                   const SimTK::MobilizedBody& patella, const KinematicKneeTable& t)
        : SimTK::Constraint::Custom::Implementation(matter, 0, patella.isEmptyHandle() ? 5 : 6, 0) {
        knee_ = addConstrainedMobilizer(tibia);
        auto add = [&](ConstrainedMobilizerIndex m, int u, const std::vector<double>& column) {
            coupled_.push_back({m, MobilizerUIndex(u), kinematicKneeSplineOfExtension(t.flexion_rad, column)});
        };
        add(knee_, TibiofemoralJoint::Adduction, t.adduction_rad);
        add(knee_, TibiofemoralJoint::InternalRotation, t.internalRotation_rad);
        add(knee_, TibiofemoralJoint::TranslationZ, t.tz_m);
        add(knee_, TibiofemoralJoint::TranslationX, t.tx_m);
        add(knee_, TibiofemoralJoint::TranslationY, t.ty_m);
        if (!patella.isEmptyHandle()) add(addConstrainedMobilizer(patella), 0, t.patellaTy_m);  // q = ty - ty0
        setDisabledByDefault(true);
    }
    Implementation* clone() const override { return new Implementation(*this); }

    // verr_i = u_i - s_i'(q_e) u_e
    void calcVelocityErrors(const SimTK::State& s, const Array_<SpatialVec, ConstrainedBodyIndex>&,
                            const Array_<Real, ConstrainedUIndex>& u, Array_<Real>& verr) const override {
        const Real qe = extensionQ(s), ue = getOneU(s, u, knee_, kExtensionU);
        for (size_t i = 0; i < coupled_.size(); ++i) {
            const CoupledSpeed& c = coupled_[i];
            verr[unsigned(i)] = getOneU(s, u, c.mobilizer, c.u) - c.ofExtension.derivative(qe, 1) * ue;
        }
    }
    // d/dt verr_i = udot_i - s_i' udot_e - s_i'' u_e^2 (qdot_e = u_e on the Bushing)
    void calcVelocityDotErrors(const SimTK::State& s, const Array_<SpatialVec, ConstrainedBodyIndex>&,
                               const Array_<Real, ConstrainedUIndex>& udot, Array_<Real>& vaerr) const override {
        const Real qe = extensionQ(s), ue = getOneUFromState(s, knee_, kExtensionU);
        const Real uedot = getOneUDot(s, udot, knee_, kExtensionU);
        for (size_t i = 0; i < coupled_.size(); ++i) {
            const CoupledSpeed& c = coupled_[i];
            vaerr[unsigned(i)] = getOneUDot(s, udot, c.mobilizer, c.u) - c.ofExtension.derivative(qe, 1) * uedot -
                                 c.ofExtension.derivative(qe, 2) * ue * ue;
        }
    }
    // Generalized forces ~V * lambda (V = d verr / d u), the transpose of the
    // equations above: non-working, like the kinematic knee's own joint.
    void addInVelocityConstraintForces(const SimTK::State& s, const Array_<Real>& lambda,
                                       Array_<SpatialVec, ConstrainedBodyIndex>&,
                                       Array_<Real, ConstrainedUIndex>& mobilityForces) const override {
        const Real qe = extensionQ(s);
        for (size_t i = 0; i < coupled_.size(); ++i) {
            const CoupledSpeed& c = coupled_[i];
            addInOneMobilityForce(s, c.mobilizer, c.u, lambda[unsigned(i)], mobilityForces);
            addInOneMobilityForce(s, knee_, kExtensionU, -c.ofExtension.derivative(qe, 1) * lambda[unsigned(i)],
                                  mobilityForces);
        }
    }

private:
    static constexpr int kExtension = TibiofemoralJoint::Extension;
    inline static const MobilizerUIndex kExtensionU{kExtension};
    Real extensionQ(const SimTK::State& s) const { return getOneQFromState(s, knee_, MobilizerQIndex(kExtension)); }

    ConstrainedMobilizerIndex knee_;
    std::vector<CoupledSpeed> coupled_;
};

}  // namespace

SimTK::Constraint::Custom PassivePathKneeCoupling::create(SimTK::SimbodyMatterSubsystem& matter,
                                                          const SimTK::MobilizedBody::Bushing& tibiofemoral,
                                                          const SimTK::MobilizedBody& patella,
                                                          const KinematicKneeTable& table) {
    return SimTK::Constraint::Custom(new Implementation(matter, tibiofemoral, patella, table));
}

}  // namespace kneesim
