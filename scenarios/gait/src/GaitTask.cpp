#include "kneesim/GaitTask.h"

#include "kneesim/InputError.h"
#include "kneesim/KneeFlexionTask.h"

#include <cmath>
#include <set>

namespace kneesim {

namespace {

const std::shared_ptr<const SimTK::Function>& trajectoryOf(const GaitTaskOptions& o, const std::string& name) {
    const auto f = o.trajectories.find(name);
    if (f == o.trajectories.end() || !f->second)
        throw InputError(o.origin, "coordinate '" + name + "'", "the trial gives no motion for it (check the mapping)");
    return f->second;
}

void checkOptions(const KneeModel& model, const GaitTaskOptions& o) {
    if (o.tracked.empty()) throw InputError(o.origin, "task.tracked", "no coordinate to track");
    if (!(std::isfinite(o.reserveOptimalForce_Nm) && o.reserveOptimalForce_Nm >= 0))
        throw InputError(o.origin, "task.reserve_optimal_force_Nm", "expected a finite number >= 0");
    std::set<std::string> seen;
    for (const GaitTrackedCoordinate& t : o.tracked) {
        model.findCoordinate(t.coordinate);  // InputError naming the model file
        if (!(std::isfinite(t.kp) && t.kp > 0 && std::isfinite(t.kv) && t.kv > 0))
            throw InputError(o.origin, "task.kp / task.kv of '" + t.coordinate + "'", "gains must be positive");
        if (!seen.insert(t.coordinate).second)
            throw InputError(o.origin, "task.tracked", "'" + t.coordinate + "' is listed twice");
        trajectoryOf(o, t.coordinate);
    }
    for (const std::string& p : o.prescribed) {
        model.findCoordinate(p);
        if (!seen.insert(p).second)
            throw InputError(o.origin, "task.prescribed",
                             "'" + p + "' is listed twice or is also tracked (a coordinate is one or the other)");
        trajectoryOf(o, p);
    }
}

std::map<std::string, std::shared_ptr<const SimTK::Function>> prescribedFunctions(const GaitTaskOptions& o) {
    std::map<std::string, std::shared_ptr<const SimTK::Function>> p;
    for (const std::string& name : o.prescribed) p[name] = trajectoryOf(o, name);
    return p;
}

}  // namespace

std::vector<MuscleCmcTarget> setUpGaitTask(KneeModel& model, const GaitTaskOptions& o) {
    checkOptions(model, o);
    prescribeCoordinates(model, prescribedFunctions(o));
    std::vector<MuscleCmcTarget> targets;
    for (const GaitTrackedCoordinate& t : o.tracked) {
        MuscleCmcTarget m;
        m.coordinate = t.coordinate;
        m.trajectory = trajectoryOf(o, t.coordinate);
        m.kp = t.kp;
        m.kv = t.kv;
        m.reserveOptimalForce = o.reserveOptimalForce_Nm;
        targets.push_back(std::move(m));
    }
    return targets;
}

SimTK::State gaitTaskInitialState(const KneeModel& model, const GaitTaskOptions& o, double t0_s) {
    SimTK::State s = model.system().getDefaultState();
    s.setTime(t0_s);
    std::map<std::string, std::shared_ptr<const SimTK::Function>> all = prescribedFunctions(o);
    for (const GaitTrackedCoordinate& t : o.tracked) all[t.coordinate] = trajectoryOf(o, t.coordinate);
    setCoordinatesOnFunctions(model, s, all);
    model.system().realize(s, SimTK::Stage::Position);
    model.equilibrateMuscles(s);
    return s;
}

}  // namespace kneesim
