#include "kneesim/KneeFlexionTask.h"

#include "kneesim/InputError.h"

#include <cmath>

namespace kneesim {

namespace {
const double kDeg = SimTK::Pi / 180;

// mean + amplitude sin(omega t + phase), with its first two time derivatives.
class Sinusoid : public SimTK::Function {
public:
    Sinusoid(double mean, double amplitude, double omega_rad_per_s, double phase_rad)
        : mean_(mean), amp_(amplitude), w_(omega_rad_per_s), ph_(phase_rad) {}
    double calcValue(const SimTK::Vector& x) const override { return mean_ + amp_ * std::sin(w_ * x[0] + ph_); }
    double calcDerivative(const SimTK::Array_<int>& d, const SimTK::Vector& x) const override {
        const double a = w_ * x[0] + ph_;
        switch (d.size()) {
            case 1:
                return amp_ * w_ * std::cos(a);
            case 2:
                return -amp_ * w_ * w_ * std::sin(a);
            case 3:
                return -amp_ * w_ * w_ * w_ * std::cos(a);
            default:
                return 0;
        }
    }
    int getArgumentSize() const override { return 1; }
    int getMaxDerivativeOrder() const override { return 3; }

private:
    double mean_, amp_, w_, ph_;
};

std::shared_ptr<const SimTK::Function> kneeTrajectory(const KneeFlexionTaskOptions& o) {
    const double mean = 0.5 * (o.minFlexion_deg + o.maxFlexion_deg) * kDeg;
    const double amp = 0.5 * (o.maxFlexion_deg - o.minFlexion_deg) * kDeg;
    return std::make_shared<Sinusoid>(mean, amp, 2 * SimTK::Pi * o.frequency_Hz, -SimTK::Pi / 2);
}

void requireFinite(double v, const char* name) {
    if (!std::isfinite(v)) throw InputError("knee-flexion task", name, "not set (expected a finite number)");
}

void checkOptions(const KneeFlexionTaskOptions& o) {
    requireFinite(o.minFlexion_deg, "min_flexion_deg");
    requireFinite(o.maxFlexion_deg, "max_flexion_deg");
    requireFinite(o.frequency_Hz, "frequency_Hz");
    requireFinite(o.ankleAngle_deg, "ankle_angle_deg");
    requireFinite(o.kneeKp, "knee_kp");
    requireFinite(o.kneeKv, "knee_kv");
    requireFinite(o.ankleKp, "ankle_kp");
    requireFinite(o.ankleKv, "ankle_kv");
    requireFinite(o.reserveOptimalForce_Nm, "reserve_optimal_force_Nm");
    if (!(o.minFlexion_deg < o.maxFlexion_deg))
        throw InputError("knee-flexion task", "min_flexion_deg, max_flexion_deg",
                         "the minimum (" + std::to_string(o.minFlexion_deg) + ") must be below the maximum (" +
                             std::to_string(o.maxFlexion_deg) + ")");
    if (!(o.frequency_Hz > 0)) throw InputError("knee-flexion task", "frequency_Hz", "must be positive");
    if (!(o.reserveOptimalForce_Nm >= 0))
        throw InputError("knee-flexion task", "reserve_optimal_force_Nm", "must be >= 0");
    if (o.kneeCoordinate.empty() || o.ankleCoordinate.empty())
        throw InputError("knee-flexion task", "knee_coordinate, ankle_coordinate",
                         "not set (expected coordinate names)");
}

/// The child bodies of the held joints (the mobilizers that are held).
std::vector<std::string> heldBodies(const KneeModel& model, const KneeFlexionTaskOptions& o) {
    std::vector<std::string> bodies;
    for (const std::string& name : o.heldJoints) {
        const JointSpec* found = nullptr;
        std::string all;
        for (const JointSpec& j : model.spec().joints) {
            if (j.name == name) found = &j;
            all += (all.empty() ? "" : ", ") + j.name;
        }
        if (!found || !model.hasBody(found->child))
            throw InputError(model.spec().sourceFile, "joints",
                             "the knee-flexion task holds joint '" + name +
                                 "', which the model does not have (its joints: " + all + ")");
        bodies.push_back(found->child);
    }
    return bodies;
}
}  // namespace

double kneeFlexionTaskTarget_deg(const KneeFlexionTaskOptions& o, double t) {
    SimTK::Vector x(1, t);
    return kneeTrajectory(o)->calcValue(x) / kDeg;
}

std::vector<MuscleCmcTarget> setUpKneeFlexionTask(KneeModel& model, const KneeFlexionTaskOptions& o) {
    checkOptions(o);
    const std::vector<std::string> bodies = heldBodies(model, o);
    model.findCoordinate(o.kneeCoordinate);
    model.findCoordinate(o.ankleCoordinate);
    auto onHeldJoint = [&](const std::string& coordinate) {
        const SimTK::MobilizedBodyIndex b = model.findCoordinate(coordinate).body;
        for (const std::string& h : bodies)
            if (model.body(h).getMobilizedBodyIndex() == b) return true;
        return false;
    };
    for (const auto& p : o.heldPosture_deg)
        if (!onHeldJoint(p.first) || !model.findCoordinate(p.first).rotational)
            throw InputError(model.spec().sourceFile, "coordinate '" + p.first + "'",
                             "a held posture names rotational coordinates of the held joints only");
    std::map<std::string, bool> used;
    for (const auto& p : o.prescribed) used[p.first] = false;
    for (const std::string& b : bodies) {
        const SimTK::MobilizedBodyIndex body = model.body(b).getMobilizedBodyIndex();
        bool anyPrescribed = false;
        for (const KneeModel::Coordinate& c : model.coordinates())
            anyPrescribed = anyPrescribed || (c.body == body && o.prescribed.count(c.name));
        if (!anyPrescribed) {  // the whole mobilizer held: a lock, no constraint equations (cheaper)
            model.holdMobilizer(b);
            continue;
        }
        for (const KneeModel::Coordinate& c : std::vector<KneeModel::Coordinate>(model.coordinates())) {
            if (c.body != body) continue;
            const auto p = o.prescribed.find(c.name);
            if (p == o.prescribed.end()) {
                model.holdCoordinate(c.name);
            } else {
                model.prescribeCoordinate(c.name, p->second);
                used[c.name] = true;
            }
        }
    }
    std::string held;
    for (const std::string& j : o.heldJoints) held += (held.empty() ? "" : ", ") + j;
    for (const auto& u : used)
        if (!u.second)
            throw InputError(
                model.spec().sourceFile, "coordinate '" + u.first + "'",
                "only coordinates of the held joints (" + held + ") can be prescribed in the knee-flexion task");
    std::vector<MuscleCmcTarget> t(2);
    t[0].coordinate = o.kneeCoordinate;
    t[0].trajectory = kneeTrajectory(o);
    t[0].kp = o.kneeKp;
    t[0].kv = o.kneeKv;
    t[0].reserveOptimalForce = o.reserveOptimalForce_Nm;
    t[1].coordinate = o.ankleCoordinate;
    t[1].trajectory = std::make_shared<SimTK::Function::Constant>(o.ankleAngle_deg * kDeg, 1);
    t[1].kp = o.ankleKp;
    t[1].kv = o.ankleKv;
    t[1].reserveOptimalForce = o.reserveOptimalForce_Nm;
    return t;
}

void setCoordinatesOnFunctions(const KneeModel& model, SimTK::State& s,
                               const std::map<std::string, std::shared_ptr<const SimTK::Function>>& functions) {
    const SimTK::Vector t(1, s.getTime());
    const SimTK::Array_<int> d1(1, 0);
    for (const auto& [name, f] : functions) {
        const KneeModel::Coordinate& c = model.findCoordinate(name);
        s.updQ()[model.qIndex(s, c)] = c.sign * f->calcValue(t);
        s.updU()[model.uIndex(s, c)] = c.sign * f->calcDerivative(d1, t);
    }
}

namespace {
// Every q of one mobilizer as a function of time (q = sign f(t), the user's
// convention mapped to the mobility's). Position level: Simbody writes q, qdot
// and qdotdot from these and integrates none of them; no constraint equation
// (a PrescribedMotion constraint per coordinate adds a Lagrange multiplier to
// every realization).
class PrescribedMobilizerMotion : public SimTK::Motion::Custom::Implementation {
public:
    PrescribedMobilizerMotion(std::vector<std::shared_ptr<const SimTK::Function>> f, std::vector<double> sign)
        : f_(std::move(f)), sign_(std::move(sign)) {}
    Implementation* clone() const override { return new PrescribedMobilizerMotion(*this); }
    SimTK::Motion::Level getLevel(const SimTK::State&) const override { return SimTK::Motion::Position; }
    void calcPrescribedPosition(const SimTK::State& s, int nq, SimTK::Real* q) const override {
        t_[0] = s.getTime();
        for (int i = 0; i < nq; ++i) q[i] = sign_[size_t(i)] * f_[size_t(i)]->calcValue(t_);
    }
    void calcPrescribedPositionDot(const SimTK::State& s, int nq, SimTK::Real* qdot) const override {
        derivative(s, nq, qdot, d1());
    }
    void calcPrescribedPositionDotDot(const SimTK::State& s, int nq, SimTK::Real* qdotdot) const override {
        derivative(s, nq, qdotdot, d2());
    }

private:
    static const SimTK::Array_<int>& d1() {
        static const SimTK::Array_<int> d(1, 0);
        return d;
    }
    static const SimTK::Array_<int>& d2() {
        static const SimTK::Array_<int> d(2, 0);
        return d;
    }
    void derivative(const SimTK::State& s, int nq, SimTK::Real* out, const SimTK::Array_<int>& d) const {
        t_[0] = s.getTime();
        for (int i = 0; i < nq; ++i) out[i] = sign_[size_t(i)] * f_[size_t(i)]->calcDerivative(d, t_);
    }
    std::vector<std::shared_ptr<const SimTK::Function>> f_;  // per mobilizer q
    std::vector<double> sign_;
    mutable SimTK::Vector t_{1, 0.0};  // the argument, sized once (no allocation per call)
};
}  // namespace

void prescribeCoordinates(KneeModel& model,
                          const std::map<std::string, std::shared_ptr<const SimTK::Function>>& prescribed) {
    for (const auto& [name, f] : prescribed) {
        model.findCoordinate(name);
        if (!f) throw InputError(model.spec().sourceFile, "coordinate '" + name + "'", "no prescribed function");
    }
    // Group by mobilizer: wholly prescribed ones get a Motion.
    std::map<SimTK::MobilizedBodyIndex, std::vector<const KneeModel::Coordinate*>> byBody;
    for (const KneeModel::Coordinate& c : model.coordinates()) byBody[c.body].push_back(&c);
    bool motions = false;
    const SimTK::State& defaults = model.system().getDefaultState();
    std::map<SimTK::MobilizedBodyIndex, int> numQ;
    for (const auto& [body, coords] : byBody) numQ[body] = model.matter().getMobilizedBody(body).getNumQ(defaults);
    for (const auto& [body, coords] : byBody) {
        SimTK::MobilizedBody& mb = model.matter().updMobilizedBody(body);
        const int nq = numQ[body];
        bool all = int(coords.size()) == nq;
        for (const KneeModel::Coordinate* c : coords) all = all && prescribed.count(c->name);
        if (all) {
            std::vector<std::shared_ptr<const SimTK::Function>> f(static_cast<std::size_t>(nq));
            std::vector<double> sign(static_cast<std::size_t>(nq), 1.0);
            for (const KneeModel::Coordinate* c : coords) {
                f[size_t(c->mobilizerQ)] = prescribed.at(c->name);
                sign[size_t(c->mobilizerQ)] = c->sign;
            }
            SimTK::Motion::Custom(mb, new PrescribedMobilizerMotion(std::move(f), std::move(sign)));
            motions = true;
            continue;
        }
        for (const KneeModel::Coordinate* c : coords)
            if (prescribed.count(c->name)) model.prescribeCoordinate(c->name, prescribed.at(c->name));
    }
    if (motions) model.system().realizeTopology();
}

SimTK::State kneeFlexionTaskInitialState(const KneeModel& model, const KneeFlexionTaskOptions& o,
                                         const std::vector<MuscleCmcTarget>* targets) {
    SimTK::State s = model.system().getDefaultState();
    auto set = [&](const std::string& name, double value) {
        const KneeModel::Coordinate& c = model.findCoordinate(name);
        s.updQ()[model.qIndex(s, c)] = c.sign * value;
    };
    // The held posture (e.g. the pelvis's first rotation about its z axis,
    // +90 deg: the anterior axis up, supine), then the tracked coordinates.
    for (const auto& p : o.heldPosture_deg) set(p.first, p.second * kDeg);
    set(o.kneeCoordinate, kneeFlexionTaskTarget_deg(o, 0.0) * kDeg);
    set(o.ankleCoordinate, o.ankleAngle_deg * kDeg);
    if (targets) {  // start on the tracked trajectories
        std::map<std::string, std::shared_ptr<const SimTK::Function>> tracked;
        for (const MuscleCmcTarget& t : *targets) tracked[t.coordinate] = t.trajectory;
        setCoordinatesOnFunctions(model, s, tracked);
    }
    setCoordinatesOnFunctions(model, s, o.prescribed);  // start on the prescribed motion
    model.system().realize(s, SimTK::Stage::Position);
    model.equilibrateMuscles(s);
    return s;
}

}  // namespace kneesim
