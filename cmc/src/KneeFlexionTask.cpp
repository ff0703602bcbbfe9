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
            case 1: return amp_ * w_ * std::cos(a);
            case 2: return -amp_ * w_ * w_ * std::sin(a);
            case 3: return -amp_ * w_ * w_ * w_ * std::cos(a);
            default: return 0;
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

void require(const KneeModel& model, const char* body) {
    if (!model.hasBody(body))
        throw InputError(model.spec().sourceFile, std::string("bodies.") + body,
                         "the knee-flexion task needs a body named '" + std::string(body) + "'");
}
}  // namespace

double kneeFlexionTaskTarget_deg(const KneeFlexionTaskOptions& o, double t) {
    SimTK::Vector x(1, t);
    return kneeTrajectory(o)->calcValue(x) / kDeg;
}

std::vector<MuscleCmcTarget> setUpKneeFlexionTask(KneeModel& model, const KneeFlexionTaskOptions& o) {
    for (const char* b : {"pelvis", "femur", "calcaneus", "toes"}) require(model, b);
    model.findCoordinate("knee_flexion");
    model.findCoordinate("ankle_angle");
    std::map<std::string, bool> used;
    for (const auto& p : o.prescribed) used[p.first] = false;
    for (const char* b : {"pelvis", "femur", "calcaneus", "toes"}) {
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
    for (const auto& u : used)
        if (!u.second)
            throw InputError(model.spec().sourceFile, "coordinate '" + u.first + "'",
                             "only the pelvis, hip, subtalar and mtp coordinates can be prescribed in the knee-flexion task");
    std::vector<MuscleCmcTarget> t(2);
    t[0].coordinate = "knee_flexion";
    t[0].trajectory = kneeTrajectory(o);
    t[0].kp = o.kneeKp;
    t[0].kv = o.kneeKv;
    t[0].reserveOptimalForce = o.reserveOptimalForce_Nm;
    t[1].coordinate = "ankle_angle";
    t[1].trajectory = std::make_shared<SimTK::Function::Constant>(o.ankleAngle_deg * kDeg, 1);
    t[1].kp = o.ankleKp;
    t[1].kv = o.ankleKv;
    t[1].reserveOptimalForce = o.reserveOptimalForce_Nm;
    return t;
}

SimTK::State kneeFlexionTaskInitialState(const KneeModel& model, const KneeFlexionTaskOptions& o,
                                         const std::vector<MuscleCmcTarget>* targets) {
    SimTK::State s = model.system().getDefaultState();
    auto set = [&](const char* name, double value) {
        const KneeModel::Coordinate& c = model.findCoordinate(name);
        s.updQ()[model.qIndex(s, c)] = c.sign * value;
    };
    // The pelvis's first rotation is about its z axis (3-1-2): +90 deg turns
    // the anterior axis up (supine, posterior tilt).
    model.body("pelvis").setOneQ(s, SimTK::MobilizerQIndex(0), o.pelvisTilt_deg * kDeg);
    model.body("femur").setOneQ(s, SimTK::MobilizerQIndex(0), o.hipFlexion_deg * kDeg);
    set("knee_flexion", kneeFlexionTaskTarget_deg(o, 0.0) * kDeg);
    set("ankle_angle", o.ankleAngle_deg * kDeg);
    const SimTK::Vector t0(1, 0.0);
    const SimTK::Array_<int> d1(1, 0);
    if (targets)
        for (const MuscleCmcTarget& t : *targets) {  // start on the tracked trajectories
            const KneeModel::Coordinate& c = model.findCoordinate(t.coordinate);
            s.updQ()[model.qIndex(s, c)] = c.sign * t.trajectory->calcValue(t0);
            s.updU()[model.uIndex(s, c)] = c.sign * t.trajectory->calcDerivative(d1, t0);
        }
    for (const auto& p : o.prescribed) {  // start on the prescribed motion
        const KneeModel::Coordinate& c = model.findCoordinate(p.first);
        s.updQ()[model.qIndex(s, c)] = c.sign * p.second->calcValue(t0);
        s.updU()[model.uIndex(s, c)] = c.sign * p.second->calcDerivative(d1, t0);
    }
    model.system().realize(s, SimTK::Stage::Position);
    model.equilibrateMuscles(s);
    return s;
}

}  // namespace kneesim
