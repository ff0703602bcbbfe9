#include "kneesim/LaxityProtocol.h"

#include "PassiveFlexionRows.h"

#include "kneesim/BodyLoad.h"
#include "kneesim/CartilageContact.h"
#include "kneesim/InputError.h"
#include "kneesim/KneeModel.h"
#include "kneesim/LigamentSet.h"
#include "kneesim/ModelFile.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace kneesim {
namespace {

constexpr double kDeg = 57.29577951308232;  // degrees per radian

/// theta(t) rising smoothly 0 -> max over T and back to 0 over the next T (a
/// raised cosine: zero speed at both ends and at the top), as extension = -theta.
class ExtensionProfile : public SimTK::Function {
public:
    ExtensionProfile(double maxFlexion_rad, double halfCycle_s)
        : a_(maxFlexion_rad / 2), w_(SimTK::Pi / halfCycle_s), end_(2 * halfCycle_s) {}
    SimTK::Real calcValue(const SimTK::Vector& x) const override {
        double t = std::clamp(x[0], 0.0, end_);
        return -a_ * (1 - std::cos(w_ * t));
    }
    SimTK::Real calcDerivative(const SimTK::Array_<int>& d, const SimTK::Vector& x) const override {
        double t = x[0];
        if (t < 0 || t > end_) return 0;
        switch (d.size()) {
            case 1:
                return -a_ * w_ * std::sin(w_ * t);
            case 2:
                return -a_ * w_ * w_ * std::cos(w_ * t);
            default:
                return 0;
        }
    }
    int getArgumentSize() const override { return 1; }
    int getMaxDerivativeOrder() const override { return 2; }

private:
    double a_, w_, end_;
};

/// A constant whose value a rig can change between runs (the flexion angle the
/// settling constraint holds).
class HeldValue : public SimTK::Function {
public:
    explicit HeldValue(std::shared_ptr<double> v) : v_(std::move(v)) {}
    SimTK::Real calcValue(const SimTK::Vector&) const override { return *v_; }
    SimTK::Real calcDerivative(const SimTK::Array_<int>&, const SimTK::Vector&) const override { return 0; }
    int getArgumentSize() const override { return 1; }
    int getMaxDerivativeOrder() const override { return 2; }

private:
    std::shared_ptr<double> v_;
};

struct LoadAxes {
    SimTK::Vec3 direction;  // unit, femur frame
    bool isTorque;
};

LoadAxes axesFor(LaxityTest t, double th) {
    switch (t) {
        case LaxityTest::AnteriorPosterior:
            return {SimTK::Vec3(std::cos(th), -std::sin(th), 0), false};
        case LaxityTest::InternalExternal:
            return {SimTK::Vec3(std::sin(th), std::cos(th), 0), true};
        case LaxityTest::VarusValgus:
            return {SimTK::Vec3(std::cos(th), -std::sin(th), 0), true};
        default:
            return {SimTK::Vec3(0), false};
    }
}

double peakFor(LaxityTest t, const LaxityOptions& o) {
    switch (t) {
        case LaxityTest::AnteriorPosterior:
            return o.apPeakForce_N;
        case LaxityTest::InternalExternal:
            return o.iePeakTorque_Nm;
        case LaxityTest::VarusValgus:
            return o.vvPeakTorque_Nm;
        default:
            return 0;
    }
}

}  // namespace

const char* laxityTestName(LaxityTest t) {
    switch (t) {
        case LaxityTest::Passive:
            return "passive";
        case LaxityTest::AnteriorPosterior:
            return "ap";
        case LaxityTest::InternalExternal:
            return "ie";
        case LaxityTest::VarusValgus:
            return "vv";
    }
    return "?";
}

LaxityTest parseLaxityTest(const std::string& name, const std::string& origin) {
    for (LaxityTest t :
         {LaxityTest::Passive, LaxityTest::AnteriorPosterior, LaxityTest::InternalExternal, LaxityTest::VarusValgus})
        if (name == laxityTestName(t)) return t;
    throw InputError(origin, name, "unknown laxity test '" + name + "' (expected passive, ap, ie or vv)");
}

std::string LoadCurve::primaryRestraint(int direction, const std::vector<std::string>& bundles) const {
    if (steps.empty()) return "";
    const LoadStep& s = direction > 0 ? steps.back() : steps.front();
    if (s.load * direction <= 0) return "";
    double best = 0;
    std::string who;
    for (size_t i = 0; i < s.bundleComponent.size(); ++i) {
        double resisting = -s.bundleComponent[i] * direction;
        if (resisting > best) {
            best = resisting;
            who = bundles[i];
        }
    }
    return who;
}

double LoadCurve::peakDisplacement(int direction) const {
    if (steps.empty()) return std::numeric_limits<double>::quiet_NaN();
    const LoadStep& s = direction > 0 ? steps.back() : steps.front();
    return s.load * direction > 0 ? s.displacement : std::numeric_limits<double>::quiet_NaN();
}

ModelSpec prepareLaxitySpec(ModelSpec spec, const LaxityConditions& conditions, const std::string& origin) {
    spec.gravity_m_per_s2 = SimTK::Vec3(0);
    for (const std::string& b : conditions.removedBundles) removeLigament(spec, b, origin);
    for (auto& m : spec.muscles) m.params.defaultActivation = m.params.minimumActivation;
    return spec;
}

LaxityRig::LaxityRig(const ModelSpec& spec) : spec_(spec), model_(std::make_unique<KneeModel>(spec)) {
    if (!model_->hasTibiofemoralJoint())
        throw InputError(spec.sourceFile, "joints", "the laxity protocols need a tibiofemoral_6dof joint");
    load_ = &model_->addBodyLoad(model_->tibiaBodyName(), model_->femurBodyName());
    // For dynamic settling only (neither changes any static equilibrium): the
    // flexion can be held by a constraint, and the free coordinates get viscous
    // damping near critical for the tibia and patella (translations N s/m,
    // rotations N m s/rad).
    heldExtension_ = std::make_shared<double>(0.0);
    model_->addPrescribedCoordinate(model_->tibiofemoral(), TibiofemoralJoint::Extension,
                                    new HeldValue(heldExtension_));
    for (int i : {TibiofemoralJoint::Adduction, TibiofemoralJoint::InternalRotation})
        model_->addCoordinateDamper(model_->tibiofemoral(), i, 0.1);
    for (int i : {TibiofemoralJoint::TranslationX, TibiofemoralJoint::TranslationY, TibiofemoralJoint::TranslationZ})
        model_->addCoordinateDamper(model_->tibiofemoral(), i, 2000.0);
    if (model_->hasPatellofemoralJoint()) model_->addCoordinateDamper(model_->patellofemoral(), 0, 400.0);
}

void LaxityRig::settleDynamically(SimTK::State& s, double duration_s, const LaxityOptions& o) const {
    const KneeModel& m = *model_;
    *heldExtension_ = s.getQ()[m.extensionQ(s)];
    s.updU() = 0;
    const double t0 = s.getTime();
    SimTK::RungeKuttaMersonIntegrator integ(m.system());
    integ.setAccuracy(std::max(o.integratorAccuracy, 1e-5));
    integ.setConstraintTolerance(1e-8);
    SimTK::TimeStepper ts(m.system(), integ);
    ts.initialize(s);
    ts.stepTo(t0 + duration_s);
    const SimTK::State& e = integ.getState();
    s.updQ() = e.getQ();
    s.updZ() = e.getZ();
    s.updU() = 0;
    s.setTime(t0);
}

EquilibriumResult LaxityRig::solveEquilibrium(SimTK::State& s, const LaxityOptions& o) const {
    const KneeModel& m = *model_;
    EquilibriumOptions eo = o.equilibrium;
    eo.onConfigurationChange = [&m](SimTK::State& st) { m.equilibrateMuscles(st); };
    eo.maxStepPerQ = m.secondaryKneeMaxSteps();
    EquilibriumResult r = solveStaticEquilibrium(m.system(), s, m.secondaryKneeQs(s), eo);
    for (int attempt = 0; attempt < o.settleAttempts && !r.converged; ++attempt) {
        settleDynamically(s, o.settleDuration_s, o);
        r = solveStaticEquilibrium(m.system(), s, m.secondaryKneeQs(s), eo);
    }
    if (o.frame) o.frame(m, s);
    return r;
}

LaxityRig::~LaxityRig() = default;

std::vector<std::string> LaxityRig::bundleNames() const {
    std::vector<std::string> n;
    if (const LigamentSet* l = model_->ligaments())
        for (int i = 0; i < l->getNumBundles(); ++i) n.push_back(l->getBundle(i).name);
    return n;
}

EquilibriumResult LaxityRig::solveNeutral(SimTK::State& s, double flexion_deg, const LaxityOptions& o) const {
    const KneeModel& m = *model_;
    // Continuation in flexion from the state's current angle: each solve starts
    // close to its answer (a flexed knee started from the extended secondary
    // coordinates would begin centimetres deep in the condyles).
    const SimTK::QIndex qe = m.extensionQ(s);
    const double from_deg = -s.getQ()[qe] * kDeg;
    const int n = std::max(1, int(std::ceil(std::abs(flexion_deg - from_deg) / 10.0)));
    EquilibriumResult r;
    for (int k = 1; k <= n; ++k) {
        s.updQ()[qe] = -(from_deg + (flexion_deg - from_deg) * k / n) / kDeg;
        r = solveEquilibrium(s, o);
        if (!r.converged && k < n) r.converged = true;  // intermediate angles only guide
    }
    return r;
}

namespace {
// Why a load step counts as a dislocated knee (empty if it does not): its
// tibia moved further from the neutral than the study's limits.
std::string dislocationAt(const LoadStep& step, const TibiofemoralCoordinates& n, const LaxityOptions& o) {
    const TibiofemoralCoordinates& c = step.coordinates;
    const double moved_m = (c.translation_m - n.translation_m).norm();
    if (moved_m > o.dislocationTranslation_m)
        return "the tibia moved " + std::to_string(1000 * moved_m) + " mm from its neutral (limit " +
               std::to_string(1000 * o.dislocationTranslation_m) + " mm)";
    const double turned_rad = std::max(std::abs(c.adduction_rad - n.adduction_rad),
                                       std::abs(c.internalRotation_rad - n.internalRotation_rad));
    if (turned_rad > o.dislocationRotation_rad)
        return "the tibia turned " + std::to_string(turned_rad * kDeg) + " deg from its neutral (limit " +
               std::to_string(o.dislocationRotation_rad * kDeg) + " deg)";
    return "";
}
}  // namespace

LoadCurve LaxityRig::runLoadTest(LaxityTest test, double flexion_deg, const LaxityOptions& o, StopToken stop) const {
    const KneeModel& m = *model_;
    const double th = flexion_deg / kDeg;
    const LoadAxes axesF = axesFor(test, th);  // femur frame
    const double peak = peakFor(test, o);
    const SimTK::Vec3 point_T = o.apApplicationPoint_T + SimTK::Vec3(0, 0, o.apApplicationOffsetML_m);
    const SimTK::MobilizedBody& tibia = m.body(m.tibiaBodyName());
    const SimTK::MobilizedBodyIndex tibiaIx = tibia.getMobilizedBodyIndex();

    LoadCurve curve;
    curve.test = test;
    curve.flexion_deg = flexion_deg;

    SimTK::State s = m.initialState();
    load_->setLoad(s, SimTK::Vec3(0), point_T, SimTK::Vec3(0));
    EquilibriumResult r0 = solveNeutral(s, flexion_deg, o);
    if (!r0.converged) {
        curve.failure = "no zero-load equilibrium at " + std::to_string(flexion_deg) + " deg: " + r0.message;
        return curve;
    }
    curve.neutral = TibiofemoralJoint::getCoordinates(s, m.tibiofemoral());
    m.system().realize(s, SimTK::Stage::Position);
    // Readouts are in Ground: express the femur-frame load axis there (the femur
    // is fixed in the rig, so this rotation is constant).
    const LoadAxes axes{m.body(m.femurBodyName()).getBodyRotation(s) * axesF.direction, axesF.isTorque};
    const double neutralPoint = ~axes.direction * tibia.findStationLocationInGround(s, point_T);

    EquilibriumOptions eo = o.equilibrium;
    eo.onConfigurationChange = [&m](SimTK::State& st) { m.equilibrateMuscles(st); };
    eo.maxStepPerQ = m.secondaryKneeMaxSteps();
    const std::vector<SimTK::QIndex> freeQ = m.secondaryKneeQs(s);

    auto record = [&](const SimTK::State& st, double load, const EquilibriumResult& r) {
        m.system().realize(st, SimTK::Stage::Dynamics);
        LoadStep step;
        step.load = load;
        step.converged = r.converged;
        step.residual = r.residual;
        step.coordinates = TibiofemoralJoint::getCoordinates(st, m.tibiofemoral());
        step.patellaTy_m = m.hasPatellofemoralJoint() ? m.patellaTy(st) : 0;
        const TibiofemoralCoordinates& c = step.coordinates;
        const TibiofemoralCoordinates& n = curve.neutral;
        switch (test) {
            case LaxityTest::AnteriorPosterior:
                step.displacement =
                    1000 * (~axes.direction * tibia.findStationLocationInGround(st, point_T) - neutralPoint);
                step.coupledRotation_deg = (c.internalRotation_rad - n.internalRotation_rad) * kDeg;
                break;
            case LaxityTest::InternalExternal:
                step.displacement = (c.internalRotation_rad - n.internalRotation_rad) * kDeg;
                step.coupledRotation_deg = (c.adduction_rad - n.adduction_rad) * kDeg;
                break;
            default:
                step.displacement = (c.adduction_rad - n.adduction_rad) * kDeg;
                step.coupledRotation_deg = (c.internalRotation_rad - n.internalRotation_rad) * kDeg;
        }
        auto component = [&](const SimTK::SpatialVec& F) {
            return axes.isTorque ? ~axes.direction * F[0] : ~axes.direction * F[1];
        };
        if (const LigamentSet* l = m.ligaments())
            for (int i = 0; i < l->getNumBundles(); ++i)
                step.bundleComponent.push_back(component(l->getBodyForce(st, i, tibiaIx)));
        if (const CartilageContact* c2 = m.contact())
            for (int p = 0; p < c2->getNumPlanes(); ++p)
                step.contactComponent += component(c2->getForceOnPlaneBody(st, p));
        curve.steps.push_back(step);
    };

    record(s, 0.0, r0);
    for (int dir : {-1, +1}) {
        SimTK::State sd = s;
        for (int k = 1; k <= o.loadSteps && !curve.interrupted; ++k) {
            if (stop.requested()) {
                curve.interrupted = true;
                curve.failure += std::string(curve.failure.empty() ? "" : "; ") + "interrupted";
                break;
            }
            double load = dir * peak * k / o.loadSteps;
            SimTK::Vec3 v = load * axesF.direction;  // BodyLoad takes femur-frame vectors
            load_->setLoad(sd, axes.isTorque ? SimTK::Vec3(0) : v, point_T, axes.isTorque ? v : SimTK::Vec3(0));
            EquilibriumResult r = solveEquilibrium(sd, o);
            if (!r.converged)  // keep the step (flagged) and go on from it
                curve.failure += std::string(curve.failure.empty() ? "" : "; ") + "no equilibrium at load " +
                                 std::to_string(load) + " (" + r.message + ")";
            record(sd, load, r);
            const std::string dislocation = dislocationAt(curve.steps.back(), curve.neutral, o);
            if (!dislocation.empty()) {  // no further load in this direction
                curve.failure += std::string(curve.failure.empty() ? "" : "; ") + "the knee dislocated at load " +
                                 std::to_string(load) + ": " + dislocation;
                break;
            }
        }
    }
    std::sort(curve.steps.begin(), curve.steps.end(),
              [](const LoadStep& a, const LoadStep& b) { return a.load < b.load; });
    curve.ok = curve.failure.empty();
    return curve;
}

int trackedAttachmentBundle(const LigamentSet* ligs, const std::vector<std::string>& tracked) {
    int best = -1;
    for (int i = 0; ligs && i < ligs->getNumBundles(); ++i) {
        if (std::find(tracked.begin(), tracked.end(), ligs->getBundle(i).name) == tracked.end()) continue;
        if (best < 0 || ligs->getBundle(i).insertion_B[0] < ligs->getBundle(best).insertion_B[0]) best = i;
    }
    return best;
}

PassiveFlexionResult LaxityRig::runPassiveFlexion(const LaxityOptions& o, StopToken stop) const {
    PassiveFlexionResult res;
    KneeModel m(spec_);
    m.addPrescribedCoordinate(m.tibiofemoral(), TibiofemoralJoint::Extension,
                              new ExtensionProfile(o.passiveMaxFlexion_deg / kDeg, o.passiveHalfCycle_s));
    PassiveFlexionRows rows(m, o.passiveTrackedBundles, res);
    char method[160];
    std::snprintf(method, sizeof method,
                  "forward sweep 0 -> %g -> 0 deg in %g s (undamped: rings about the equilibrium path)",
                  o.passiveMaxFlexion_deg, 2 * o.passiveHalfCycle_s);
    res.method = method;

    res.table = StoTable("passive_flexion", rows.labels());

    SimTK::State s = m.initialState();
    s.setTime(0);
    EquilibriumOptions eo = o.equilibrium;
    eo.onConfigurationChange = [&m](SimTK::State& st) { m.equilibrateMuscles(st); };
    eo.maxStepPerQ = m.secondaryKneeMaxSteps();
    s.updQ()[m.extensionQ(s)] = 0;
    EquilibriumResult r0 = solveStaticEquilibrium(m.system(), s, m.secondaryKneeQs(s), eo);
    if (!r0.converged) {
        res.failure = "no equilibrium at full extension: " + r0.message;
        return res;
    }
    m.system().realize(s, SimTK::Stage::Position);
    rows.setReference(s);

    auto record = [&](const SimTK::State& st) {
        m.system().realize(st, SimTK::Stage::Velocity);
        res.table.appendRow(st.getTime(), rows.row(st));
        if (o.frame) o.frame(m, st);
    };

    SimTK::RungeKuttaMersonIntegrator integ(m.system());
    integ.setAccuracy(o.integratorAccuracy);
    integ.setConstraintTolerance(1e-8);
    SimTK::TimeStepper ts(m.system(), integ);
    ts.initialize(s);
    record(integ.getState());
    const double end = 2 * o.passiveHalfCycle_s;
    try {
        for (double t = o.passiveReportInterval_s; t <= end + 1e-9; t += o.passiveReportInterval_s) {
            if (stop.requested()) {
                res.interrupted = true;
                res.failure = "interrupted at t = " + std::to_string(integ.getTime()) + " s";
                return res;
            }
            ts.stepTo(t);
            record(integ.getState());
        }
        res.ok = true;
    } catch (const std::exception& e) {
        res.failure = "integration failed at t = " + std::to_string(integ.getTime()) + " s: " + e.what();
    }
    return res;
}

}  // namespace kneesim
