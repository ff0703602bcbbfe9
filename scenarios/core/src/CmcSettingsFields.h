#pragma once
// The [cmc] keys every CMC study file shares (knee_flexion.toml, gait.toml):
// window_s, integrator_accuracy, optimizer (exact | ipopt), path_length
// (predicted | linear), activation_change_time_s. Each study reads its own
// further keys (capacity, passive_path, loads_at) and lists all of its keys
// in allowOnly.
#include "StudyFile.h"
#include "kneesim/KinematicKnee.h"
#include "kneesim/MuscleCmc.h"

#include <memory>
#include <string>

namespace kneesim::detail {

inline void readSharedCmcSettings(const FieldTable& c, MuscleCmcSettings& settings) {
    settings.window_s = reqInRange(c, "window_s", 1e-4, 0.1);
    settings.integratorAccuracy = reqInRange(c, "integrator_accuracy", 1e-10, 1e-1);
    const std::string optimizer = c.reqString("optimizer");
    if (optimizer != "exact" && optimizer != "ipopt") c.fail("optimizer", "expected exact or ipopt");
    settings.ipoptOnly = optimizer == "ipopt";
    const std::string pathLength = c.reqString("path_length");
    if (pathLength != "predicted" && pathLength != "linear") c.fail("path_length", "expected predicted or linear");
    settings.predictPathAcceleration = pathLength == "predicted";
    settings.activationChangeTime_s = reqInRange(c, "activation_change_time_s", 0.0, 1e3);
}

/// The `capacity` key of `t`: constrained, coupled or plain.
inline std::string reqCapacity(const FieldTable& t) {
    const std::string c = t.reqString("capacity");
    if (c != "constrained" && c != "coupled" && c != "plain")
        t.fail("capacity", "expected constrained, coupled or plain, got '" + c + "'");
    return c;
}

/// A study's capacity name (constrained, coupled or plain; the loaders check
/// it) as the controller's settings: the mode and, for "coupled", the
/// kinematic-knee table the secondary coordinates follow.
inline void applyCapacity(const std::string& capacity, const std::string& passivePathFile,
                          MuscleCmcSettings& settings) {
    settings.capacityMode = capacity == "plain"     ? AccelerationCapacity::Mode::Plain
                            : capacity == "coupled" ? AccelerationCapacity::Mode::KneeCoupled
                                                    : AccelerationCapacity::Mode::KneeConstrained;
    if (capacity == "coupled")
        settings.passivePath = std::make_shared<KinematicKneeTable>(loadKinematicKneeTable(passivePathFile));
}

}  // namespace kneesim::detail
